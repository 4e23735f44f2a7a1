"""The streams' table (rotor_rig/engine/streams.py, docs/engine.md §4) against what reads it: the
engine's chunk has a block of every row and of nothing else, at the row's rate; every step a row
names is registered and every raw record is the whole record of one row; a run file holds
exactly the rows marked for it, and the sweep's size estimate counts their samples."""

from __future__ import annotations

import h5py
import numpy as np
import pytest
from helpers import REPO
from scipy.io import loadmat

from rotor_rig.config import load_config
from rotor_rig.engine.engine import Engine
from rotor_rig.engine.recording import StepRecords
from rotor_rig.engine.stream_steps import STEPS
from rotor_rig.engine.streams import STREAMS, stream
from rotor_rig.jobs.dataset_export import read_run, write_run
from rotor_rig.jobs.dataset_run import simulate_run
from rotor_rig.jobs.sweep_estimate import estimate_sweep
from rotor_rig.jobs.sweep_plan import plan_sweep

FAST = REPO / "config" / "fast.yaml"
RUN_FILE = {row.name for row in STREAMS if row.run_file is not None}


def test_the_table_names_each_stream_once_and_what_it_names_exists():
    cfg = load_config(FAST)
    names = [row.name for row in STREAMS]
    assert len(set(names)) == len(names) and all(stream(n).name == n for n in names)
    for row in STREAMS:
        assert row.record in StepRecords._fields
        assert all(step in STEPS for step in row.before + row.after), row
        assert row.decimation is None or isinstance(getattr(cfg.simulation, row.decimation), int)
    # every raw record is the whole record of exactly one stream (which gives its width)
    assert sorted(row.record for row in STREAMS if row.columns is None) == sorted(StepRecords._fields)


def test_the_chunk_has_a_block_of_every_stream_of_the_table_and_of_nothing_else():
    cfg = load_config(FAST)
    e = Engine(cfg)
    chunk = e.advance(e.h * round((e.output_delay + 0.005) / e.h))   # past every filter's delay
    assert list(chunk.blocks) == list(e.streams) == [row.name for row in STREAMS]
    for row in STREAMS:
        block = chunk.blocks[row.name]
        assert block.rate == pytest.approx(row.rate(cfg.simulation), rel=1e-12)
        assert (block.names, block.units) == e.streams[row.name]
        assert block.data.shape[1] == len(block.names) and block.data.shape[0] > 0


@pytest.mark.timeout(300)
def test_a_run_file_holds_exactly_the_streams_marked_for_it_and_the_estimate_counts_their_samples(tmp_path):
    doc = {"base": str(FAST), "settle": 0.02, "duration": 0.05, "grid": {"fault": ["healthy"], "speed_rpm": [1800]}}
    native = plan_sweep(doc, tmp_path).runs[0]
    streams = simulate_run(native)
    assert set(streams) == RUN_FILE
    for fmt, rate in (("hdf5", "native"), ("mat", 12000)):
        plan = plan_sweep({**doc, "export": {"format": fmt, "sample_rate": rate}}, tmp_path)
        spec = plan.runs[0]
        path = tmp_path / spec.file_name
        write_run(path, spec, streams)
        meta, back = read_run(path)
        assert set(back) == RUN_FILE
        if fmt == "hdf5":
            with h5py.File(path) as f:
                assert set(f) == RUN_FILE
        else:
            stored = {k for k in loadmat(path) if not k.startswith("__")}
            assert stored == {"metadata"} | {f"{n}{s}" for n in RUN_FILE
                                             for s in ("", "_channels", "_units", "_sample_rate")}
        for name, s in back.items():
            assert s["channels"] == list(streams[name]["names"])
            if stream(name).run_file == "native":
                assert s["rate"] == float(streams[name]["rate"])
            else:
                assert s["rate"] == (float(streams[name]["rate"]) if rate == "native" else rate) == meta["sample_rate"]
        # the size estimate before any file: the run file's samples × 8 bytes, from the table
        est = estimate_sweep(plan, tmp_path / f"empty_{fmt}", num_cpus=1)
        samples = sum(np.size(s["data"]) for s in back.values())
        assert est["estimated_bytes"] == pytest.approx(8 * samples, rel=0.01)
