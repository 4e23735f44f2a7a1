"""Run files in the common bearing-data layout (``export.format: bearing_datasets``; docs/datasets.md §8).

The layout that the ``bearing-datasets`` package (0.3, table schema version 2) reads for every data
set it builds: ``metadata.parquet``, one row per signal (one channel of one run) with the standard
columns and vocabularies; ``signals/part-*.parquet``, the samples, one row per signal
(``signal_id``, ``signal``: a list of float64) in row groups that the metadata's ``signal_file``,
``signal_row_group`` and ``signal_row`` point into; ``manifest.json``, the table's column
descriptions, counts and content hash. ``bearing_datasets.Dataset(folder)`` opens such a folder.

A sweep's run writes one part, ``signals/part-<run name>.parquet`` (its signals in one row group,
the run's metadata — every label of the HDF5 file's attributes, the resolved config — as the
Parquet file's key-value metadata under ``rotor_rig``): the part is the sweep's run file, made,
skipped, checked and indexed as an HDF5 file is (``index.parquet`` lists the parts). The folder's
``metadata.parquet`` and ``manifest.json`` are written from the parts on disk at the end of every
sweep command (:func:`write_layout`), each only when its content changed: a command that made
nothing leaves both as they were. The writer needs pyarrow and pandas only; the package itself
reads the folder back (the tests).
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import math
import os
import re
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["LAYOUT_FILES", "PART_PREFIX", "SCHEMA_VERSION", "SIGNALS_DIR", "layout_rows", "millimetres", "read_part",
           "read_part_metadata", "write_layout", "write_part"]

SCHEMA_VERSION = 2   # of the bearing-datasets metadata table (its schema.SCHEMA_VERSION in 0.3)
SIGNALS_DIR = "signals"
PART_PREFIX = "part-"
LAYOUT_FILES = ("metadata.parquet", "manifest.json")   # rewritten from the parts at the end of a sweep
RIG_KEY = b"rotor_rig"   # the part's key-value metadata: the run's labels and its signals' rows

FAULT_TYPE = {"healthy": "normal", "inner_race": "inner", "outer_race": "outer", "ball": "rolling_element",
              "inner_and_outer_race": "inner+outer"}
"""The rig's fault (``damage.location``) → the layout's ``fault_type`` ('+'-joined parts)."""
UNITS = {"m/s^2": ("acceleration", "m/s^2", 1.0), "m": ("displacement", "m", 1.0), "rad": ("angle", "rad", 1.0),
         "rad/s": ("speed", "rpm", 60.0 / (2.0 * math.pi)), "N m": ("torque", "Nm", 1.0), "V": ("voltage", "V", 1.0)}
"""A channel's unit in the rig → (quantity, the layout's unit, factor): a speed in rad/s is stored in rpm."""

FAULT_ORIGIN_NOTE = (
    "artificial for every faulty run, none for a healthy one: the rig's defects are geometric notches the "
    "simulation places on the race or ball (docs/model.md §3.5); a run-to-failure series grows a notch's width "
    "by a prescribed law (docs/model.md §3.14), which is not a fault grown in a real bearing. The layout's "
    "'real' is kept for measured natural faults, so a simulated set is never mistaken for one.")

# the rig's labels kept as extra columns, with their descriptions (the run's metadata, docs/datasets.md §3)
RIG_COLUMNS: dict[str, str] = {
    "stream": "the rig's stream the channel belongs to (accelerometer, tachometer, speed, displacement)",
    "rig_unit": "the channel's unit in the rig's HDF5 file (a speed in rad/s is stored here in rpm)",
    "fault": "the rig's fault label: healthy or damage.location (inner_race, outer_race, ball, inner_and_outer_race)",
    "bearing": "the bearing the defect is on (1 or 2, rotor.bearing_positions order); the test bearing",
    "fault_width": "defect width along the rolling direction, m; 0 if healthy",
    "fault_depth": "defect depth, m; 0 if healthy",
    "fault_angle_deg": "defect angle, deg, from fault_angle_reference; 0 if healthy",
    "fault_angle_reference": "what fault_angle_deg counts from; 'none' if healthy",
    "speed_end_rpm": "speed at the recording's end, rpm (a ramp's end speed; speed_rpm for a constant speed)",
    "profile": "the sweep's speed profile: constant, or ramp (smoothstep from speed_rpm to speed_end_rpm)",
    "radial_load": "static radial load, N, at load_position along load_direction_deg",
    "load_direction_deg": "direction of the radial load, deg",
    "load_position": "axial position of the radial load, m",
    "brake_torque": "brake torque, N m",
    "seed": "noise seed of the sensor noise and the machine background",
    "background_scale": "factor on every level of the base scenario's machine background (docs/model.md §7)",
    "background_rms": "RMS of the machine background per accelerometer channel at the run's speed, m/s^2",
    "sensor_noise_rms": "the accelerometer's noise floor, m/s^2 RMS",
    "duration": "recorded duration, s",
    "settle": "time run before the recording (not recorded), s",
    "sample_rate": "the run's accelerometer sample rate, Hz",
    "ball_count": "balls in the bearing",
    "ball_diameter": "ball diameter, m",
    "pitch_diameter": "pitch diameter, m",
    "contact_angle_deg": "contact angle, deg (deep groove: 0)",
    "radial_clearance": "diametral radial clearance, m",
    "preload": "preload per race contact, N",
    "accelerometer_resonance": "mounted accelerometer resonance, Hz",
    "accelerometer_location": "where the accelerometers sit: outer_ring or housing (docs/model.md §7.2)",
    "config_hash": "the rig's run id: a hash of everything that decides the run (docs/datasets.md §1)",
    "software_version": "rotor_rig version that simulated the run",
    "compute_s": "wall time of the simulation on the machine that ran it, s",
    "snapshot": "a series snapshot's number (0 first)",
    "running_time": "a snapshot's running time, s (= time_s)",
    "rul": "remaining life to the series' failure criterion, s (= rul_s)",
    "over_rolling_cycles": "over-rolling cycles of the defect since its initiation",
    "failure_width": "the series' failure criterion: the defect width, m",
    "failure_time": "the running time at which the width reaches failure_width, s",
    "growth_law": "the series' growth law (docs/model.md §3.14)",
    "series_fault": "the defect site the series grows",
    "series_id": "the series' id: a hash of its plan (docs/datasets.md §6)",
}
SERIES_RIG = ("snapshot", "running_time", "rul", "over_rolling_cycles", "failure_width", "failure_time",
              "growth_law", "series_fault", "series_id")

# the layout's standard columns this writer fills, in the layout's order, with what they hold here
STANDARD: dict[str, str] = {
    "dataset": "the folder's name",
    "signal_id": "<recording_id>/<channel>",
    "recording_id": "the run's condition-coded name with its run id (docs/datasets.md §3)",
    "native_label": "the rig's label: healthy, inner_race, outer_race, ball, inner_and_outer_race",
    "channel": "the rig's channel name (bearing1_0deg_radial, tachometer, rotor_speed, disc_x, ...)",
    "sensor_location": "test_bearing: the bearing the run's defect is on (damage.bearing, also for a healthy run); "
                       "support_bearing: the other one; rig_shaft, rig_rotor (the disc), motor",
    "fs": "the channel's sample rate, Hz",
    "n_samples": "samples of the channel",
    "fault_type": "from the rig's fault: normal, inner, outer, rolling_element, inner+outer",
    "fault_location": "test_bearing (once per fault_type part); none if healthy",
    "sensor_at_fault": "the sensor's location is the fault's",
    "signal_file": "the run's part in signals/",
    "signal_row_group": "row group of the part (one per run)",
    "signal_row": "row in that row group",
    "quantity": "acceleration, tachometer, speed, angle, torque or displacement",
    "unit": "m/s^2, V, rpm, rad, Nm, m (simulated, calibrated: no conversion needed)",
    "sensitivity": "none: the values are physical units",
    "axis": "radial/tangential (accelerometers, at their angle on the ring), x/y (displacements), none",
    "sensor_mounting": "outer_ring or pedestal (accelerometer_location outer_ring or housing), shaft (the "
                       "key-phasor), none for the model's states that no sensor measures",
    "speed_rpm": "the set shaft speed, rpm (a ramp's start speed)",
    "speed_profile": "constant; increasing or decreasing for a ramp",
    "load": "the static radial load (radial_load), N",
    "load_unit": "N",
    "operating_condition": "N<rpm>_F<radial load N>_M<brake torque N m>, as in the file names",
    "fault_origin": FAULT_ORIGIN_NOTE,
    "fault_size_mm": "defect width along the rolling direction (fault_width), mm; 0 if healthy",
    "fault_severity": "the defect's width and depth; none if healthy",
    "fault_severity_level": "rank of (width, depth) within the folder's runs of one fault_type, 1 the smallest; "
                            "0 if healthy",
    "bearing_id": "series-<series_id> for a run-to-failure series (one bearing); else B<bearing>-<fault code and "
                  "size> (the same defect at every condition is one bearing, as CWRU's ids)",
    "bearing_model": "the bearing's designation",
    "bpfo": "of the bearing's geometry, contact angle 0 (rotor_rig/analysis/bearing_frequencies.py)",
    "bpfi": "as bpfo",
    "bsf": "as bpfo (the ball spin frequency, not 2 x BSF)",
    "ftf": "as bpfo",
    "run_id": "the series' id (series_id): one run to failure",
    "time_s": "the snapshot's running time (running_time), s",
    "rul_s": "the remaining life to the series' failure width (rul), s",
}
SERIES_STANDARD = ("run_id", "time_s", "rul_s")


def _json_default(x: Any) -> Any:
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, tuple):
        return list(x)
    raise TypeError(f"not JSON: {type(x).__name__}")


def _bearing_of(channel: str) -> int | None:
    m = re.search(r"(?:bearing|cage|inner_ring|ring)(\d+)", channel)
    return int(m.group(1)) if m else None


def channel_labels(stream: str, channel: str, unit: str, test_bearing: int, accelerometer_location: str
                   ) -> dict[str, Any]:
    """The layout's sensor labels of one of the rig's channels: quantity, unit, the factor from the
    rig's unit, axis, sensor_location and sensor_mounting."""
    quantity, out_unit, factor = UNITS.get(unit, ("unknown", "unknown", 1.0))
    if stream == "tachometer":
        quantity = "tachometer"
    b = _bearing_of(channel)
    if b is not None:
        location = "test_bearing" if b == test_bearing else "support_bearing"
    elif channel.startswith("disc"):
        location = "rig_rotor"
    elif channel.startswith("motor"):
        location = "motor"
    else:
        location = "rig_shaft"
    axis = next((a for a in ("radial", "tangential") if channel.endswith(f"_{a}")), None)
    if axis is None:
        axis = channel[-1] if stream == "displacement" and channel[-2:] in ("_x", "_y") else "none"
    if stream == "accelerometer":
        mounting = "outer_ring" if accelerometer_location == "outer_ring" else "pedestal"
    elif stream == "tachometer":
        mounting = "shaft"
    else:
        mounting = "none"
    return {"quantity": quantity, "unit": out_unit, "factor": factor, "axis": axis, "sensor_location": location,
            "sensor_mounting": mounting}


def write_part(path: Path, recording_id: str, meta: dict[str, Any], streams: dict[str, dict[str, Any]]) -> None:
    """Write a run's part at ``path``: one row per channel of ``streams`` ({name: {data (n, channels),
    rate, names, units}}), signal ids ``<recording_id>/<channel>``, float64 in the layout's units,
    one row group, zstd; the run's metadata ``meta`` and each signal's labels (its stream, the
    rig's unit, sample rate, samples, SHA-256 of dtype name and bytes, as the package's content
    hash takes them) as the file's key-value metadata."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    ids, arrays, signals = [], [], []
    for name, s in streams.items():
        data = np.asarray(s["data"], dtype=np.float64).reshape(len(s["data"]), -1)
        for j, (channel, unit) in enumerate(zip(s["names"], s["units"], strict=True)):
            lab = channel_labels(name, str(channel), str(unit), int(meta["bearing"]),
                                 str(meta["accelerometer_location"]))
            x = np.ascontiguousarray(data[:, j] * lab.pop("factor"), dtype="<f8")
            sid = f"{recording_id}/{channel}"
            ids.append(sid)
            arrays.append(x)
            signals.append({"signal_id": sid, "channel": str(channel), "stream": name, "rig_unit": str(unit),
                            "fs": float(s["rate"]), "n_samples": int(x.size),
                            "sha256": hashlib.sha256(x.dtype.name.encode() + x.tobytes()).hexdigest(), **lab})
    offsets = np.concatenate([[0], np.cumsum([a.size for a in arrays])]).astype(np.int32)
    table = pa.table({"signal_id": pa.array(ids, pa.string()),
                      "signal": pa.ListArray.from_arrays(pa.array(offsets), pa.array(np.concatenate(arrays)))})
    doc = {"recording_id": recording_id, "metadata": meta, "signals": signals}
    table = table.replace_schema_metadata({RIG_KEY: json.dumps(doc, default=_json_default).encode()})
    pq.write_table(table, path, compression="zstd", compression_level=7, row_group_size=len(ids))


def _part_doc(path: Path) -> dict[str, Any]:
    import pyarrow.parquet as pq

    kv = pq.read_schema(path).metadata or {}
    if RIG_KEY not in kv:
        raise ValueError(f"{path.name}: not a rotor_rig part (no {RIG_KEY.decode()} metadata)")
    return json.loads(kv[RIG_KEY])


def read_part_metadata(path: Path) -> dict[str, Any]:
    """The run's metadata of a part (what an HDF5 run file holds as attributes)."""
    return _part_doc(path)["metadata"]


def read_part(path: Path) -> tuple[dict[str, Any], dict[str, dict[str, Any]]]:
    """(metadata, {stream: {data, rate, channels, units}}) of a part, as
    :func:`~rotor_rig.jobs.dataset_export.read_run` gives a run file's: each stream's channels as
    columns (a one-channel stream as a vector), in the layout's units (a speed in rpm)."""
    import pyarrow.parquet as pq

    doc = _part_doc(path)
    table = pq.read_table(path)
    col = table.column("signal").combine_chunks()
    offsets, values = col.offsets.to_numpy(), col.values.to_numpy(zero_copy_only=False)
    row = {sid: i for i, sid in enumerate(table.column("signal_id").to_pylist())}
    grouped: dict[str, list[dict[str, Any]]] = {}
    for s in doc["signals"]:
        grouped.setdefault(s["stream"], []).append(s)
    streams = {}
    for name, sigs in grouped.items():
        cols = [values[offsets[row[s["signal_id"]]]:offsets[row[s["signal_id"]] + 1]] for s in sigs]
        data = cols[0] if len(cols) == 1 else np.column_stack(cols)
        streams[name] = {"data": data, "rate": float(sigs[0]["fs"]), "channels": [s["channel"] for s in sigs],
                         "units": [s["unit"] for s in sigs]}
    return doc["metadata"], streams


def _fault_code(meta: dict[str, Any]) -> str:
    from .sweep_plan import FAULT_CODES

    code = FAULT_CODES.get(meta["fault"], meta["fault"])
    if meta["fault"] != "healthy":
        code += f"-w{round(meta['fault_width'] * 1e6)}-d{round(meta['fault_depth'] * 1e6)}"
    return code


def _speed_profile(meta: dict[str, Any]) -> str:
    start, end = float(meta["speed_rpm"]), float(meta["speed_end_rpm"])
    if meta.get("profile") != "ramp" or end == start:
        return "constant"
    return "increasing" if end > start else "decreasing"


def _contains(a: str, b: str) -> bool:
    return a == b or (b.startswith(a + "_") and not b.endswith("_supply"))


def _at_fault(sensor: str, fault_location: str) -> bool:
    """The layout's rule: the sensor's location is one of the fault's parts, contains it or is in it."""
    return sensor != "unknown" and any(_contains(sensor, f) or _contains(f, sensor)
                                       for f in fault_location.split("+") if f not in ("none", "unknown"))


def millimetres(metres: float) -> float:
    """A width in m as mm, rounded to 1e-9 mm: the decimal a scenario states (0.18e-3 m is
    0.18 mm, not 0.18000000000000002), so that ``fault_size_mm == 0.18`` selects CWRU's size."""
    return round(float(metres) * 1e3, 9)


def _run_rows(part: Path, doc: dict[str, Any], dataset: str) -> list[dict[str, Any]]:
    """The metadata rows of one part (``fault_severity_level`` filled later, across the folder)."""
    meta = doc["metadata"]
    healthy = meta["fault"] == "healthy"
    if meta["fault"] not in FAULT_TYPE:
        raise ValueError(f"{part.name}: fault {meta['fault']!r} has no fault_type in the bearing_datasets layout "
                         f"(known: {', '.join(FAULT_TYPE)})")
    fault_type = FAULT_TYPE[meta["fault"]]
    fault_location = "none" if healthy else "+".join(["test_bearing"] * len(fault_type.split("+")))
    series = meta.get("snapshot") is not None
    run: dict[str, Any] = {
        "dataset": dataset, "recording_id": doc["recording_id"], "native_label": meta["label"],
        "fault_type": fault_type, "fault_location": fault_location,
        "speed_rpm": float(meta["speed_rpm"]), "speed_profile": _speed_profile(meta),
        "load": float(meta["radial_load"]), "load_unit": "N",
        "operating_condition": f"N{round(meta['speed_rpm'])}_F{round(meta['radial_load']):04d}"
                               f"_M{meta['brake_torque']:.1f}",
        "fault_origin": "none" if healthy else "artificial",
        "fault_size_mm": 0.0 if healthy else millimetres(meta["fault_width"]),
        "fault_severity": "none" if healthy else (f"width {meta['fault_width'] * 1e3:.4g} mm, "
                                                   f"depth {meta['fault_depth'] * 1e3:.4g} mm"),
        "bearing_id": f"series-{meta['series_id']}" if series and meta.get("series_id")
        else f"B{meta['bearing']}-{_fault_code(meta)}",
        "bearing_model": str(meta["bearing_designation"]),
        "bpfo": float(meta["BPFO_per_shaft_hz"]), "bpfi": float(meta["BPFI_per_shaft_hz"]),
        "bsf": float(meta["BSF_per_shaft_hz"]), "ftf": float(meta["FTF_per_shaft_hz"]),
        "_severity": (float(meta["fault_width"]), float(meta["fault_depth"])),
    }
    if series:
        run |= {"run_id": meta.get("series_id"), "time_s": float(meta["running_time"]), "rul_s": float(meta["rul"])}
    for key in RIG_COLUMNS:
        if key in ("stream", "rig_unit"):
            continue
        if key in SERIES_RIG and not series:
            run[key] = None
            continue
        run[key] = meta.get(key)
    if healthy:
        run |= {"fault_angle_deg": 0.0, "fault_angle_reference": "none"}
    rows = []
    for i, s in enumerate(doc["signals"]):
        rows.append({**run, "signal_id": s["signal_id"], "channel": s["channel"],
                     "sensor_location": s["sensor_location"], "fs": float(s["fs"]), "n_samples": int(s["n_samples"]),
                     "sensor_at_fault": _at_fault(s["sensor_location"], fault_location),
                     "signal_file": part.name, "signal_row_group": 0, "signal_row": i,
                     "quantity": s["quantity"], "unit": s["unit"], "sensitivity": "none", "axis": s["axis"],
                     "sensor_mounting": s["sensor_mounting"], "stream": s["stream"], "rig_unit": s["rig_unit"],
                     "_sha256": s["sha256"]})
    return rows


def layout_rows(out: Path) -> tuple[Any, dict[str, Any], list[str]]:
    """(the metadata table as a DataFrame, the manifest, the parts left out as unreadable) of the
    parts in ``out/signals``. A column that some rows lack (a series' labels in a folder that also
    holds other runs, a label a run file lacks) is left out, as the layout asks; the manifest's
    notes name it."""
    import pandas as pd

    from .dataset_export import software_version

    rows: list[dict[str, Any]] = []
    skipped: list[str] = []
    dataset = out.resolve().name
    folder = out / SIGNALS_DIR
    parts = sorted(p for p in folder.glob(f"{PART_PREFIX}*.parquet") if p.is_file()) if folder.is_dir() else []
    for part in parts:
        try:
            doc = _part_doc(part)
        except Exception:   # whatever pyarrow raises on a file cut short or foreign: the sweep's check moves it
            skipped.append(part.name)
            continue
        rows.extend(_run_rows(part, doc, dataset))
    # severity levels: each fault type's distinct (width, depth), smallest first, from 1; 0 healthy
    levels: dict[str, dict[tuple[float, float], int]] = {}
    for r in rows:
        levels.setdefault(r["fault_type"], {})[r["_severity"]] = 0
    for ft, sizes in levels.items():
        for rank, size in enumerate(sorted(sizes), start=1):
            sizes[size] = 0 if ft == "normal" else rank
    for r in rows:
        r["fault_severity_level"] = levels[r["fault_type"]][r["_severity"]]
    digests = sorted((r["signal_id"], r.pop("_sha256")) for r in rows)
    for r in rows:
        r.pop("_severity")
    order = [c for c in (*STANDARD, *RIG_COLUMNS) if any(c in r for r in rows)]
    df = pd.DataFrame(rows, columns=order)
    left_out = [c for c in df.columns if df[c].isna().any()]
    df = df.drop(columns=left_out)
    df["fault_severity_level"] = df["fault_severity_level"].astype("int64")
    for c in ("n_samples", "signal_row_group", "signal_row"):
        df[c] = df[c].astype("int64")
    df["sensor_at_fault"] = df["sensor_at_fault"].astype(bool)
    content = hashlib.sha256()
    for sid, digest in digests:
        content.update(f"{sid}:{digest}\n".encode())
    notes = {"fault_origin": FAULT_ORIGIN_NOTE,
             "simulated": "every signal is simulated by rotor_rig (its model: docs/model.md); the rig's own labels "
                          "are the columns after the layout's standard ones, the whole resolved scenario of a run is "
                          "in its part's key-value metadata (rotor_rig → metadata.config_yaml)",
             "parts": "one signals/part-<run name>.parquet per run, its signals in one row group"}
    if left_out:
        notes["columns_left_out"] = (f"{', '.join(left_out)}: not filled for every row (a series' labels beside "
                                     "runs of no series, or a label an older run lacks)")
    manifest = {
        "dataset": dataset,
        "title": f"rotor_rig simulated bearing data: {dataset}",
        "license": "unspecified (simulated data; whoever made the sweep chooses its license)",
        "citation": "rotor_rig simulated data (the model: Torsvik & Pedersen, On the modeling of rotors with rolling "
                    "element bearings using bond graphs, J. Sound Vib. 2020)",
        "schema_version": SCHEMA_VERSION,
        "written_by": f"rotor_rig {software_version()}",
        "content_hash": content.hexdigest(),
        "n_recordings": int(df["recording_id"].nunique()) if len(df) else 0,
        "n_signals": len(df),
        "columns": {c: STANDARD.get(c) or RIG_COLUMNS[c] for c in df.columns},
        "notes": notes,
    }
    return df, manifest, skipped


def _replace_if_changed(out: Path, name: str, data: bytes) -> Path:
    """``out/name`` holding ``data``: written under a temporary name and renamed, unless it holds them already."""
    final = out / name
    if final.is_file() and not final.is_symlink() and final.read_bytes() == data:
        return final
    fd, tmp = tempfile.mkstemp(dir=out, prefix=f".{name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, final)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return final


def write_layout(out: Path) -> tuple[list[Path], list[str]]:
    """``metadata.parquet`` and ``manifest.json`` of the parts in ``out/signals``, each replaced only
    where its content changed, under the index's lock (``out/.index.lock``); returns (their paths,
    the parts left out as unreadable). No part: nothing is written."""
    import io

    import pyarrow as pa
    import pyarrow.parquet as pq

    df, manifest, skipped = layout_rows(out)
    if df.empty:
        return [], skipped
    buf = io.BytesIO()
    pq.write_table(pa.Table.from_pandas(df, preserve_index=False), buf, compression="zstd")
    text = (json.dumps(manifest, indent=1) + "\n").encode()
    with open(out / ".index.lock", "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        paths = [_replace_if_changed(out, "metadata.parquet", buf.getvalue()),
                 _replace_if_changed(out, "manifest.json", text)]
    return paths, skipped
