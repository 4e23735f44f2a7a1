"""``examples/health_indicators.py`` on bad input, as a user runs it: a series of one snapshot,
an ``--out`` or ``--json`` that cannot be written, a foreign file, a snapshot without a label or
stream it reads — one line on stderr naming the file and what is wrong, exit 2, and the outputs
checked before the indicators are computed (docs/datasets.md §6). The example runs as a
subprocess in the baseline and the one-snapshot case; the others call its ``main()`` with its
command line in this process (:func:`helpers.run_in_process`: the same exit code and streams, a
second each saved).

The snapshots are made without a simulation: the series' plan, its labels and metadata as the
sweep writes them (:func:`~rotor_rig.jobs.dataset_export.write_run`), and noise for streams."""

from __future__ import annotations

import importlib.util
import shutil
import subprocess
import sys
from functools import cache
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml
from helpers import REPO, run_in_process

from rotor_rig.jobs.dataset_export import write_run
from rotor_rig.jobs.sweep_plan import load_sweep

EXAMPLE = REPO / "examples" / "health_indicators.py"
SERIES = {"base": str(REPO / "config" / "fast.yaml"), "settle": 0.02, "duration": 0.05,
          "set": {"damage.location": "inner_race", "damage.depth": 0.1e-3, "damage.growth.law": "exponential",
                  "damage.growth.onset": 300.0, "damage.growth.initial_width": 0.2e-3, "damage.growth.rate": 1e-3},
          "series": {"interval": 600.0, "life": 1800.0, "failure_width": 2e-3, "seed": 3,
                     "schedule": [{"time": 0.0, "speed_rpm": 1800, "radial_load": 30.0}]}}
# the run file's streams: (rate Hz, channels, unit)
STREAMS = {"accelerometer": (25600.0, [f"bearing{b}_{a}deg_{d}" for b in (1, 2) for a in (0, 90)
                                       for d in ("radial", "tangential")], "m/s^2"),
           "displacement": (5120.0, ["disc_x", "disc_y", "inner_ring1_x", "inner_ring1_y", "inner_ring2_x",
                                     "inner_ring2_y"], "m"),
           "speed": (1024.0, ["rotor_angle", "rotor_speed"], "rad/s"),
           "tachometer": (25600.0, ["tachometer"], "V")}


def synthetic_series(folder: Path, tmp_path: Path, seed: int = 0) -> list[Path]:
    """The 4 snapshots of ``SERIES`` in ``folder`` (noise growing over life, drawn from ``seed``),
    sorted by time."""
    sweep = tmp_path / "series.yaml"
    sweep.write_text(yaml.safe_dump(SERIES))
    folder.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    paths = []
    for k, spec in enumerate(load_sweep(sweep).runs):
        streams = {}
        for name, (rate, names, unit) in STREAMS.items():
            n = round(spec.duration * rate)
            streams[name] = {"t": np.arange(n) / rate, "data": (1 + k) * rng.standard_normal((n, len(names))),
                             "names": names, "units": [unit] * len(names), "rate": np.array(rate)}
        write_run(folder / spec.file_name, spec, streams)
        paths.append(folder / spec.file_name)
    return paths


@pytest.fixture(scope="module")
def series(tmp_path_factory) -> Path:
    tmp = tmp_path_factory.mktemp("series")
    synthetic_series(tmp / "snapshots", tmp)
    return tmp / "snapshots"


def copy_of(series: Path, tmp_path: Path) -> tuple[Path, list[Path]]:
    folder = tmp_path / "snapshots"
    shutil.copytree(series, folder)
    return folder, sorted(folder.glob("*.h5"))


def example_process(*args: str | Path) -> subprocess.CompletedProcess:
    """The example as a user runs it: its own interpreter."""
    return subprocess.run([sys.executable, str(EXAMPLE), *map(str, args)], capture_output=True, text=True,
                          timeout=300)


@cache
def _example_main():
    spec = importlib.util.spec_from_file_location("health_indicators_example", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.main


def example(*args: str | Path) -> subprocess.CompletedProcess:
    """The example's ``main()`` on this command line, in this process."""
    return run_in_process(_example_main(), str(EXAMPLE), *args)


def one_line(proc: subprocess.CompletedProcess, *words: str) -> None:
    assert proc.returncode == 2, proc.stderr[-3000:]
    assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1, proc.stderr[-3000:]
    for w in words:
        assert w in proc.stderr, proc.stderr


def test_the_synthetic_series_runs_through_the_example(series, tmp_path):
    """The baseline the cases below spoil: the figure and the JSON written, exit 0."""
    proc = example_process(series, "--out", tmp_path / "hi.png", "--json", tmp_path / "hi.json")
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert (tmp_path / "hi.png").stat().st_size > 0 and (tmp_path / "hi.json").stat().st_size > 0


def test_two_lives_give_the_three_prognostic_metrics_of_their_values(series, tmp_path):
    """Two series' folders: each indicator's Coble & Hines monotonicity, trendability and
    prognosability over both lives, as rotor_rig.analysis.prognostics computes them from the
    values the JSON lists; one folder: the last two not defined (printed as '-')."""
    import json

    from rotor_rig.analysis.prognostics import prognostic_metrics

    other = tmp_path / "other"
    synthetic_series(other, tmp_path, seed=1)
    proc = example(series, other, "--out", tmp_path / "hi.png", "--json", tmp_path / "hi.json")
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "over 2 lives" in proc.stdout and "trend." in proc.stdout and "progn." in proc.stdout
    doc = json.loads((tmp_path / "hi.json").read_text())
    assert [life["folder"] for life in doc["lives"]] == [series.name, "other"]
    for name, rep in doc["indicators"].items():
        want = prognostic_metrics([life["values"][name] for life in doc["lives"]])
        assert rep["prognostic_metrics"] == pytest.approx(want), name
        assert rep["values"] == doc["lives"][0]["values"][name]
    one = example(series, "--out", tmp_path / "one.png")
    assert one.returncode == 0 and "over 1 life" in one.stdout and "give two or more folders" in one.stdout
    rms = next(line for line in one.stdout.splitlines() if line.startswith("rms "))
    assert rms.split()[5:7] == ["-", "-"]   # trendability, prognosability of one life


def test_a_series_of_one_snapshot_is_one_line(series, tmp_path):
    """Before: IndexError in the figure's title (the interval between snapshots), after the work."""
    folder, files = copy_of(series, tmp_path)
    for p in files[1:]:
        p.unlink()
    one_line(example_process(folder), files[0].name, "at least 2")
    assert not (folder / "health_indicators.png").exists()


@pytest.mark.parametrize("case", ["out_is_a_folder", "out_under_a_file", "json_is_a_folder", "out_not_png"])
def test_an_output_that_cannot_be_written_is_said_before_the_work(series, tmp_path, case):
    """Before: the indicators computed, then a traceback from savefig or write_text (a folder, a
    file where a folder should be), or the figure written as ``NAME.png`` beside the name given."""
    blocker = tmp_path / "file"
    blocker.write_text("")
    args, words = {"out_is_a_folder": (["--out", tmp_path], ["--out", "is a folder"]),
                   "out_under_a_file": (["--out", blocker / "hi.png"], ["--out", f"{blocker} is a file"]),
                   "json_is_a_folder": (["--out", tmp_path / "hi.png", "--json", tmp_path], ["--json", "is a folder"]),
                   "out_not_png": (["--out", tmp_path / "hi"], ["--out", ".png"])}[case]
    proc = example(series, *args)
    one_line(proc, *words)
    assert "indicator" not in proc.stdout   # nothing computed
    assert not list(tmp_path.glob("*.png")) and not (tmp_path / "hi.png").exists()


def test_a_missing_out_folder_is_made(series, tmp_path):
    """Before: FileNotFoundError from savefig after the work."""
    out = tmp_path / "new" / "deeper" / "hi.png"
    proc = example(series, "--out", out)
    assert proc.returncode == 0 and out.stat().st_size > 0, proc.stderr[-3000:]


@pytest.fixture
def tmpfs(tmp_path):
    """A small tmpfs of its own (needs root and mount rights; skipped otherwise)."""
    mnt = tmp_path / "tmpfs"
    mnt.mkdir()
    made = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=8m", "tmpfs", str(mnt)], capture_output=True)
    if made.returncode != 0:
        pytest.skip("cannot mount a tmpfs here: a read-only folder cannot be made otherwise for root (it "
                    "writes through a folder's mode)")
    yield mnt
    subprocess.run(["umount", str(mnt)], check=False)


def test_a_read_only_series_folder_is_said_before_the_work(series, tmp_path, tmpfs):
    """The default ``--out`` (the series' folder) on a file system remounted read-only: before,
    the indicators computed, then a traceback from savefig."""
    folder = tmpfs / "snapshots"
    shutil.copytree(series, folder)
    ro = subprocess.run(["mount", "-o", "remount,ro", str(tmpfs)], capture_output=True)
    if ro.returncode != 0:
        pytest.skip(f"cannot remount read-only: {ro.stderr.decode().strip()}")
    proc = example(folder)
    one_line(proc, "--out", str(folder / "health_indicators.png"), "Read-only file system")
    assert "indicator" not in proc.stdout


def _drop_label(path: Path, label: str) -> None:
    with h5py.File(path, "r+") as f:
        del f.attrs[label]


def _drop_stream(path: Path, stream: str) -> None:
    with h5py.File(path, "r+") as f:
        del f[stream]


@pytest.mark.parametrize("label", ["growth_law", "speed_rpm", "BPFI_per_shaft_hz", "series_fault"])
def test_a_snapshot_without_a_label_the_example_reads_is_one_line_naming_it(series, tmp_path, label):
    """Before: KeyError from the example's own reading of the labels."""
    folder, files = copy_of(series, tmp_path)
    _drop_label(files[2], label)
    one_line(example(folder, "--out", tmp_path / "hi.png"), files[2].name, repr(label))
    assert not (tmp_path / "hi.png").exists()


def test_a_snapshot_of_another_fault_site_is_one_line(series, tmp_path):
    folder, files = copy_of(series, tmp_path)
    with h5py.File(files[1], "r+") as f:
        f.attrs["series_fault"] = "cage"
    one_line(example(folder, "--out", tmp_path / "hi.png"), files[1].name, "'cage'", "inner_race")


# read by the series loader (rotor_rig/jobs/series_loader.py): a ValueError or OSError naming the
# file there, one line here
@pytest.mark.parametrize("case", ["no_rul", "no_accelerometer", "foreign_hdf5", "not_hdf5", "foreign_mat"])
def test_a_foreign_or_incomplete_file_is_one_line_naming_it(series, tmp_path, case):
    """Before: KeyError ('rul', the accelerometer, a .mat's metadata) or h5py's OSError without
    the file's name."""
    folder, files = copy_of(series, tmp_path)
    if case == "no_rul":
        bad = files[1]
        _drop_label(bad, "rul")
    elif case == "no_accelerometer":
        bad = files[1]
        _drop_stream(bad, "accelerometer")
    elif case == "foreign_hdf5":   # another tool's HDF5 that carries a snapshot number
        bad = folder / "zz_other.h5"
        with h5py.File(bad, "w") as f:
            f["x"] = np.arange(3.0)
            f.attrs["snapshot"] = 7
    elif case == "not_hdf5":
        bad = folder / "zz_notes.h5"
        bad.write_text("not HDF5\n")
    else:
        from scipy.io import savemat

        bad = folder / "zz_other.mat"
        savemat(bad, {"a": np.arange(3.0)})
    one_line(example(folder, "--out", tmp_path / "hi.png"), bad.name)
    assert not (tmp_path / "hi.png").exists()
