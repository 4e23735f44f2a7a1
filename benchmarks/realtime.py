"""Benchmarks (a), (b), (d): real-time factor of the engine, what one step costs against the contact floor.

Per preset (``paper``, ``live``, ``dataset``, ``fast``; 3600 rpm with the spall on, one core):

- F, the contact floor: the per-iteration time of the jitted ``loop`` of the script passed as
  ``--floor`` (64 contacts of the bearing part of one right-hand side, timed in this process at
  its start and at its end; every ×F ratio divides by the median of all those timings);
- µs per right-hand side (``assembly_rhs`` in a jitted loop) and ×F;
- µs per integrator step inside the compiled kernel, and µs per step of ``Engine.advance`` in
  total; their difference is the engine's Python-side cost per step (decimators, sensor
  resonance, noise; docs/engine.md §1), each ×F;
- the real-time factor RTF (simulated / wall seconds, median of ``--repeats`` runs of
  ``--seconds`` simulated in 10 ms chunks) and RTF scaled to F = 0.54 µs (RTF × F / 0.54 µs,
  to compare days on a machine whose speed varies);
- numba heap allocations (NRT) per 10 ms chunk and per step on the spun-up engine;
- with ``--nrt``: the reference-counting call sites (``NRT_incref`` / ``NRT_decref``) left in
  the optimized code of each kernel, by source line (a fresh compile with debug info in a
  subprocess: minutes);
- with ``--scaling``: wall seconds per simulated second against balls and ring orders (paper).

``--ab BASELINE_ROOT`` compares this tree with another checkout (same options): the script
re-runs itself, one variant and one repeat per subprocess, alternating the trees (ABBA order,
``--repeats`` rounds), each subprocess with its own F, and prints both side by side (medians
over rounds). The tree measured is ``ROTOR_RIG_ROOT`` (default: the one holding this script):
its ``rotor_rig`` package and its ``config/`` folder; either tree has this one's API (the engine's
``stepper``, the system's ``kernel_model``, ``rotor_rig.engine.KERNELS``, the four presets'
files).

    .venv/bin/python benchmarks/realtime.py --floor FLOOR_SCRIPT [--seconds 1.0] [--repeats 3]
    .venv/bin/python benchmarks/realtime.py --floor FLOOR_SCRIPT --only dataset fast --json out.json
    .venv/bin/python benchmarks/realtime.py --floor FLOOR_SCRIPT --ab BASELINE_ROOT [--nrt]
    .venv/bin/python benchmarks/realtime.py --nrt --only paper     # also the reference-counting sites
    .venv/bin/python benchmarks/realtime.py --scaling              # also the cost against balls and orders
"""

from __future__ import annotations

import argparse
import collections
import contextlib
import dataclasses as dc
import functools
import importlib
import io
import json
import os
import re
import runpy
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

for _var in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

SCRIPT = Path(__file__).resolve()
ROOT = Path(os.environ.get("ROTOR_RIG_ROOT") or SCRIPT.parents[1]).resolve()
sys.path.insert(0, str(ROOT))

import numba as nb  # noqa: E402
from numba.core.runtime import _nrt_python, rtsys  # noqa: E402

import rotor_rig  # noqa: E402
from rotor_rig.config import RigConfig, load_config, with_changes  # noqa: E402
from rotor_rig.engine import KERNELS  # noqa: E402
from rotor_rig.engine.engine import Engine  # noqa: E402
from rotor_rig.model.assembly import assembly_rhs  # noqa: E402
from rotor_rig.units import RPM  # noqa: E402

if not Path(rotor_rig.__file__).resolve().is_relative_to(ROOT):
    raise SystemExit(f"rotor_rig was imported from {rotor_rig.__file__}, not from the tree measured ({ROOT})")

F_REF = 0.54e-6          # s: the floor as measured on this project's 2-core machine on 2026-12-14
FLOOR_N = 200_000        # iterations of the floor's jitted loop per timing
FLOOR_TIMINGS = 5        # timings at the start and again at the end of the process
CHUNK = 0.01             # s simulated per advance
VARIANTS = ("paper", "live", "dataset", "fast", "dataset_ring")
OPT_IN = ("dataset_ring",)   # run only when named in --only: the dataset preset without its housing
RING_CHANGES: dict[str, Any] = {"housing.enabled": False, "simulation.accelerometer_location": "outer_ring"}
RHS_API = "assembly_rhs(t, y, model, drive, out)"   # the right-hand side as rhs_cost calls it


# --------------------------------------------------------------------------- configs

def variant_config(name: str) -> tuple[RigConfig, str]:
    """The preset's config from the measured tree's config/ folder, and where it came from."""
    folder = ROOT / "config"
    if name == "dataset_ring":
        cfg = load_config(folder / "dataset.yaml")
        if cfg.housing.enabled:
            cfg = with_changes(cfg, **RING_CHANGES)
        return cfg, "config/dataset.yaml without the housing (the sensor on the ring)"
    return load_config(folder / f"{name}.yaml"), f"config/{name}.yaml"


# --------------------------------------------------------------------------- the contact floor

class Floor:
    """The floor script, loaded once from the path given; ``time()`` re-times its jitted loop."""

    def __init__(self, path: str) -> None:
        self.path = path
        with contextlib.redirect_stdout(io.StringIO()):
            self.g = runpy.run_path(path, run_name="__floor__")

    def time(self, k: int = FLOOR_TIMINGS) -> list[float]:
        """Seconds per iteration of ``k`` timings of the loop."""
        g = self.g
        out = []
        for _ in range(k):
            tic = time.perf_counter()
            g["loop"](FLOOR_N, g["q"], g["v"], g["pir"], g["vir"], g["thc"], g["wc"], g["out"])
            out.append((time.perf_counter() - tic) / FLOOR_N)
        return out


def floor_record(path: str, start: list[float], end: list[float]) -> dict[str, Any]:
    return {"path": path, "iterations": FLOOR_N, "start_s": statistics.median(start),
            "end_s": statistics.median(end), "median_s": statistics.median(start + end),
            "start_samples_s": start, "end_samples_s": end}


# --------------------------------------------------------------------------- timing the kernel inside advance

class KernelTimer:
    """Wall time spent in the compiled step kernel (all calls since the last ``reset``)."""

    def __init__(self) -> None:
        self.seconds = 0.0
        self.calls = 0

    def reset(self) -> None:
        self.seconds = 0.0
        self.calls = 0

    def wrap(self, fn: Callable[..., Any]) -> Callable[..., Any]:
        if getattr(fn, "_kernel_timer", None) is self:
            return fn

        @functools.wraps(fn)
        def timed(*args: Any, **kwargs: Any) -> Any:
            tic = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                self.seconds += time.perf_counter() - tic
                self.calls += 1

        timed._kernel_timer = self  # type: ignore[attr-defined]
        return timed


class _TimedStepper:
    """Stands in for a stepper whose ``run`` cannot be replaced on the instance."""

    def __init__(self, inner: Any, run: Callable[..., Any]) -> None:
        self._inner = inner
        self.run = run

    def __getattr__(self, name: str) -> Any:
        return getattr(self._inner, name)


TIMER = KernelTimer()


def instrument(e: Engine) -> str:
    """Route the engine's kernel calls (its stepper's ``run``, which ``Engine.advance`` calls)
    through ``TIMER``; returns what is timed."""
    stepper = e.stepper
    if getattr(stepper.run, "_kernel_timer", None) is not TIMER:
        try:
            stepper.run = TIMER.wrap(stepper.run)
        except (AttributeError, TypeError):
            e.stepper = _TimedStepper(stepper, TIMER.wrap(stepper.run))
    return "stepper.run"


# --------------------------------------------------------------------------- the measurements

def spun_up(cfg: RigConfig) -> Engine:
    e = Engine(cfg)
    e.set_speed_profile(3600 * RPM, 0.02)
    e.advance(e.h * round(0.03 / e.h))
    e.set_damage(True)
    return e


def timed_runs(cfg: RigConfig, seconds: float, repeats: int) -> tuple[list[dict[str, Any]], Engine, str]:
    """``repeats`` runs of ``seconds`` simulated in 10 ms chunks on a freshly spun-up engine each:
    RTF, the wall time of ``advance`` and of the kernel inside it (None where the hook was never
    called). Returns the last engine too."""
    runs: list[dict[str, Any]] = []
    e = None
    hook = ""
    for _ in range(repeats):
        e = spun_up(cfg)
        chunk = round(CHUNK / e.h)
        n_chunks = max(1, round(seconds / (chunk * e.h)))
        steps = n_chunks * chunk
        TIMER.reset()
        tic = time.perf_counter()
        for _ in range(n_chunks):
            hook = instrument(e)   # each chunk: an engine that builds a new stepper stays timed
            e.advance(chunk * e.h)
        wall = time.perf_counter() - tic
        kernel = TIMER.seconds if TIMER.calls else None
        if kernel is None:
            print(f"warning: {hook} was never called by Engine.advance; no kernel time", file=sys.stderr)
        runs.append({"rtf": steps * e.h / wall, "wall_s": wall, "steps": steps, "kernel_s": kernel,
                     "kernel_calls": TIMER.calls, "advance_us_per_step": wall / steps * 1e6,
                     "kernel_us_per_step": None if kernel is None else kernel / steps * 1e6,
                     "overhead_us_per_step": None if kernel is None else (wall - kernel) / steps * 1e6})
    assert e is not None
    return runs, e, hook


def _median(xs: Any) -> float | None:
    """The median of the values that are not None (None if there are none)."""
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


@nb.njit(cache=False)   # not cached: the same file is compiled against either tree's assembly_rhs
def _rhs_loop_model(n: int, y: Any, model: Any, drive: Any, out: Any) -> None:
    for _ in range(n):
        assembly_rhs(0.0, y, model, drive, out)


def rhs_cost(e: Engine, batches: int = 5, batch_s: float = 0.05) -> list[float]:
    """µs per right-hand-side evaluation (:data:`RHS_API`) at the engine's state, ``batches``
    timings of about ``batch_s`` each."""
    sy = e.system
    y = e.y.copy()
    model, drive, out = sy.kernel_model(), sy.kernel_drive(), sy.rhs_buffers()

    def loop(n: int) -> None:
        _rhs_loop_model(n, y, model, drive, out)
    loop(1)
    tic = time.perf_counter()
    loop(200)
    per = (time.perf_counter() - tic) / 200
    n = max(200, round(batch_s / per))
    out_us = []
    for _ in range(batches):
        tic = time.perf_counter()
        loop(n)
        out_us.append((time.perf_counter() - tic) / n * 1e6)
    return out_us


def allocations(e: Engine) -> dict[str, float]:
    """numba heap allocations while advancing one 10 ms chunk on the spun-up engine (after a warm-up chunk)."""
    chunk = round(CHUNK / e.h)
    e.advance(chunk * e.h)
    enabled = _nrt_python.memsys_stats_enabled()
    _nrt_python.memsys_enable_stats()
    try:
        before = rtsys.get_allocation_stats()
        e.advance(chunk * e.h)
        after = rtsys.get_allocation_stats()
    finally:
        if not enabled:
            _nrt_python.memsys_disable_stats()
    steps = chunk
    out: dict[str, float] = {"steps": steps}
    for f in ("alloc", "free", "mi_alloc", "mi_free"):
        d = getattr(after, f) - getattr(before, f)
        out[f] = d
        out[f"{f}_per_step"] = d / steps
    return out


def measure_variant(name: str, seconds: float, repeats: int) -> dict[str, Any]:
    cfg, source = variant_config(name)
    runs, e, hook = timed_runs(cfg, seconds, repeats)
    rhs_us = rhs_cost(e)
    alloc = allocations(e)
    med = {k: _median(r[k] for r in runs)
           for k in ("rtf", "advance_us_per_step", "kernel_us_per_step", "overhead_us_per_step")}
    sim = cfg.simulation
    return {"config": source, "integrator": sim.integrator, "h_s": sim.step,
            "accelerometer_rate_hz": sim.accelerometer_rate, "steps_per_chunk": round(CHUNK / sim.step),
            "kernel_hook": hook, "rhs_api": RHS_API, "runs": runs, "rhs_us_batches": rhs_us, "alloc": alloc,
            "summary": {"rhs_us": statistics.median(rhs_us), **med, "alloc_per_chunk": alloc["alloc"],
                        "alloc_per_step": alloc["alloc_per_step"], "mi_alloc_per_chunk": alloc["mi_alloc"]}}


def with_floor(summary: dict[str, Any], f: float | None) -> dict[str, Any]:
    """The ×F ratios and the RTF scaled to F = 0.54 µs, added to a variant's summary."""
    if f is None:
        return summary
    out = dict(summary)
    for k in ("rhs_us", "kernel_us_per_step", "advance_us_per_step", "overhead_us_per_step"):
        out[k.replace("_us", "") + "_xF"] = None if summary[k] is None else summary[k] * 1e-6 / f
    out["rtf_at_F_ref"] = summary["rtf"] * f / F_REF
    out["F_us"] = f * 1e6
    return out


def scaling(paper: RigConfig, seconds: float) -> dict[str, float]:
    """Wall seconds per simulated second of the paper preset against balls and ring orders."""
    out = {}
    for Z in (4, 8, 16):
        # cost only: 16 balls of this size overlap in a 6202 (the model has no ball–ball contact,
        # so they simply share the races)
        cfg = dc.replace(paper, bearing=dc.replace(paper.bearing, ball_count=Z))
        runs, _, _ = timed_runs(cfg, seconds, 1)
        out[f"Z = {Z:2d} balls"] = 1 / runs[0]["rtf"]
    for orders in ((2, 3), (2, 3, 4, 5), (2, 3, 4, 5, 6, 7, 8, 9)):
        cfg = dc.replace(paper, outer_ring=dc.replace(paper.outer_ring, orders=orders))
        runs, _, _ = timed_runs(cfg, seconds, 1)
        out[f"{len(orders)} ring orders"] = 1 / runs[0]["rtf"]
    return out


# --------------------------------------------------------------------------- reference-counting call sites

_MD = re.compile(r"^!(\d+) = (?:distinct )?!(DI\w+)\((.*)\)\s*$", re.M)
_FIELD = re.compile(r'(\w+): ("(?:[^"\\]|\\.)*"|[^,]+)')
_DBG = re.compile(r"!dbg !(\d+)")


def _debug_metadata(ir: str) -> dict[str, tuple[str, dict[str, str]]]:
    """The module's DI* metadata nodes: '!N' → (kind, {field: value}) (strings unquoted)."""
    nodes = {}
    for m in _MD.finditer(ir):
        fields = {k: v.strip().strip('"') for k, v in _FIELD.findall(m.group(3))}
        nodes["!" + m.group(1)] = (m.group(2), fields)
    return nodes


def _source_file(nodes: dict[str, tuple[str, dict[str, str]]], scope: str) -> str:
    """The file of a scope (subprogram or lexical block), following the scope chain."""
    seen = set()
    while scope in nodes and scope not in seen:
        seen.add(scope)
        kind, f = nodes[scope]
        if kind == "DIFile":
            return os.path.join(f.get("directory", ""), f.get("filename", "?"))
        if "file" in f and f["file"] in nodes:
            return _source_file(nodes, f["file"])
        scope = f.get("scope", "")
    return "?"


def _short(path: str) -> str:
    """A source path relative to the tree (or to site-packages), else its name."""
    p = Path(path)
    if "site-packages" in p.parts:
        return str(Path(*p.parts[p.parts.index("site-packages") + 1:]))
    for root in (ROOT, SCRIPT.parents[1]):
        if p.is_absolute() and p.resolve().is_relative_to(root):
            return str(p.resolve().relative_to(root))
    return p.name


def _function_label(nodes: dict[str, tuple[str, dict[str, str]]], define: str) -> str:
    """Where the calls without a source line of the function defined on ``define`` (an IR line)
    belong: its subprogram's file:line and name, or the wrapper's name."""
    m = re.search(r"!dbg !(\d+)\s*\{\s*$", define)
    sub = nodes.get("!" + m.group(1)) if m else None
    if sub is not None and sub[0] == "DISubprogram":
        f = sub[1]
        where = f"{_short(_source_file(nodes, f.get('file', '')))}:{f.get('line', '?')}"
        return f"{where} {f.get('name', '?')}: entry/exit (no line)"
    name = re.search(r"@(\S+?)\(", define)
    mangled = name.group(1) if name else "?"
    kind = "Python wrapper" if "cpython" in mangled[:12] else "cfunc wrapper" if mangled.startswith("cfunc.") else "?"
    return f"({kind} of {_demangle(mangled) or mangled}, no line)"


def _demangle(mangled: str) -> str:
    """The dotted name of a numba-mangled function (``_ZN<len><name>...`` up to the ABI tag)."""
    i = mangled.find("_ZN")
    if i < 0:
        return ""
    s, i, out = mangled, i + 3, []
    while i < len(s) and s[i].isdigit():
        j = i
        while s[j].isdigit():
            j += 1
        n = int(s[i:j])
        out.append(s[j:j + n])
        i = j + n
    out = [p for p in out if p != "cpython"]
    return ".".join(out).replace("_3clocals_3e", "<locals>")


def count_refcount_sites(ir: str) -> tuple[int, collections.Counter[str]]:
    """Calls of NRT_incref / NRT_decref in one module's LLVM IR, by source file:line of the call's
    debug location (the innermost one where LLVM inlined); a call without one (a function's
    entry/exit handling of its arguments, or the Python wrapper's) by the function it is in."""
    nodes = _debug_metadata(ir)
    by_line: collections.Counter[str] = collections.Counter()
    total = 0
    function = "?"
    for line in ir.splitlines():
        if line.startswith("define "):
            function = line
            continue
        if "call void @NRT_incref(" not in line and "call void @NRT_decref(" not in line:
            continue
        total += 1
        m = _DBG.search(line)
        loc = nodes.get("!" + m.group(1)) if m else None
        if loc is None or loc[0] != "DILocation":
            by_line[_function_label(nodes, function)] += 1
            continue
        by_line[f"{_short(_source_file(nodes, loc[1].get('scope', '')))}:{loc[1].get('line', '?')}"] += 1
    return total, by_line


def nrt_worker(variant: str, out_path: str) -> None:
    """(In a subprocess with a fresh NUMBA_CACHE_DIR and NUMBA_DEBUGINFO=1.) Compile the preset's
    kernels by advancing its engine one short chunk, then count each kernel's sites."""
    cfg, _ = variant_config(variant)
    e = Engine(cfg)
    e.set_speed_profile(3600 * RPM, 0.02)
    e.set_damage(True)
    e.advance(e.h * round(0.001 / e.h))
    result: dict[str, Any] = {}
    for name in KERNELS:
        mod, fn = name.split(":")
        try:
            disp = getattr(importlib.import_module(mod), fn)
        except (ImportError, AttributeError):
            continue
        sigs = list(getattr(disp, "signatures", []))
        if not sigs:
            result[name] = {"sites": None, "signatures": 0, "by_line": {}}
            continue
        total = 0
        by_line: collections.Counter[str] = collections.Counter()
        for sig in sigs:
            n, lines = count_refcount_sites(disp.inspect_llvm(sig))
            total += n
            by_line.update(lines)
        no_line = sum(n for k, n in by_line.items() if k.endswith("(no line)") or k.endswith(", no line)"))
        result[name] = {"sites": total, "sites_without_line": no_line, "signatures": len(sigs),
                        "by_line": dict(by_line.most_common())}
    Path(out_path).write_text(json.dumps(result))


def nrt_sites(root: Path, variant: str) -> dict[str, Any]:
    """Run ``nrt_worker`` for the tree ``root`` in a subprocess (fresh compile: minutes)."""
    cache = tempfile.mkdtemp(prefix="realtime_nrt_")
    try:
        out = Path(cache) / "sites.json"
        env = {**os.environ, "NUMBA_CACHE_DIR": cache, "NUMBA_DEBUGINFO": "1", "ROTOR_RIG_ROOT": str(root)}
        p = subprocess.run([sys.executable, str(SCRIPT), "--nrt-worker", variant, "--json", str(out)], env=env,
                           capture_output=True, text=True, check=False)
        if p.returncode != 0 or not out.exists():
            return {"error": f"exit {p.returncode}: {p.stderr.strip()[-2000:]}"}
        return json.loads(out.read_text())
    finally:
        shutil.rmtree(cache, ignore_errors=True)


# --------------------------------------------------------------------------- one tree

def run_all(args: argparse.Namespace) -> dict[str, Any]:
    floor = Floor(args.floor) if args.floor else None
    f_start = floor.time() if floor else []
    result: dict[str, Any] = {
        "root": str(ROOT), "rotor_rig": rotor_rig.__file__, "python": sys.executable, "numba": nb.__version__,
        "threads": {v: os.environ[v] for v in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS")},
        "seconds": args.seconds, "repeats": args.repeats, "chunk_s": CHUNK, "F_ref_s": F_REF, "variants": {}}
    for name in selected(args):
        print(f"[{ROOT}] {name} ...", file=sys.stderr, flush=True)
        result["variants"][name] = measure_variant(name, args.seconds, args.repeats)
    if args.scaling:
        print(f"[{ROOT}] scaling ...", file=sys.stderr, flush=True)
        result["scaling"] = scaling(variant_config("paper")[0], args.scaling_seconds)
    f_end = floor.time() if floor else []
    result["floor"] = floor_record(args.floor, f_start, f_end) if floor else None
    f = result["floor"]["median_s"] if floor else None
    for v in result["variants"].values():
        v["summary"] = with_floor(v["summary"], f)
    if args.nrt:
        result["nrt"] = {}
        for name in selected(args):
            print(f"[{ROOT}] reference-counting sites, {name} (fresh compile) ...", file=sys.stderr, flush=True)
            result["nrt"][name] = nrt_sites(ROOT, name)
    return result


def selected(args: argparse.Namespace) -> list[str]:
    return [v for v in VARIANTS if (v in args.only if args.only else v not in OPT_IN)]


def print_floor(fl: dict[str, Any] | None) -> None:
    if fl is None:
        print("no --floor: ×F columns left out")
        return
    print(f"contact floor F ({fl['path']}, loop of {fl['iterations']}, median of {FLOOR_TIMINGS} timings): "
          f"start {fl['start_s'] * 1e6:.3f} µs, end {fl['end_s'] * 1e6:.3f} µs, "
          f"F = {fl['median_s'] * 1e6:.3f} µs (every ×F uses F)")


def _fmt(x: float | None, spec: str) -> str:
    """``x`` formatted to ``spec``, or a dash as wide where there is no number."""
    if x is None:
        return f"{'—':>{spec.split('.')[0]}s}"
    return format(x, spec)


def print_result(r: dict[str, Any]) -> None:
    print(f"tree {r['root']}; one core (NUMBA_NUM_THREADS={r['threads']['NUMBA_NUM_THREADS']}); 3600 rpm, spall on; "
          f"{r['seconds']:g} s simulated per run in {CHUNK * 1e3:g} ms chunks, median of {r['repeats']}")
    print_floor(r["floor"])
    has_f = r["floor"] is not None
    head = f"{'variant':8s} {'integrator':23s} {'h µs':>6s} {'acc kHz':>7s} {'RHS µs':>7s}"
    head += f" {'×F':>6s}" if has_f else ""
    for label in ("kernel", "advance", "Python"):
        head += f" {label + ' µs/step':>15s}" + (f" {'×F':>6s}" if has_f else "")
    head += f" {'RTF':>7s}" + (f" {'RTF@0.54µs':>10s}" if has_f else "")
    head += f" {'alloc/chunk':>11s} {'alloc/step':>10s} {'MemInfo/chunk':>13s}  runs (RTF)"
    print(head)
    for name, v in r["variants"].items():
        s = v["summary"]
        line = (f"{name:8s} {v['integrator']:23s} {v['h_s'] * 1e6:6.3f} {v['accelerometer_rate_hz'] / 1e3:7.1f} "
                f"{s['rhs_us']:7.2f}")
        line += f" {s['rhs_xF']:6.1f}" if has_f else ""
        for k in ("kernel", "advance", "overhead"):
            line += f" {_fmt(s[k + '_us_per_step'], '15.2f')}" + (f" {_fmt(s[k + '_per_step_xF'], '6.1f')}"
                                                                if has_f else "")
        line += f" {s['rtf']:7.4f}" + (f" {s['rtf_at_F_ref']:10.4f}" if has_f else "")
        line += (f" {s['alloc_per_chunk']:11.0f} {s['alloc_per_step']:10.3f} {s['mi_alloc_per_chunk']:13.0f}  "
                 + ", ".join(f"{x['rtf']:.4f}" for x in v["runs"]))
        print(line)
    if r["variants"]:
        v = next(iter(r["variants"].values()))
        print(f"(kernel: time inside {v['kernel_hook']}; Python = advance − kernel: decimators, resonance filter, "
              f"noise; RHS: {v['rhs_api']} in a jitted loop; alloc: numba NRT allocations in one chunk)")
    if r.get("scaling"):
        print("wall seconds per simulated second (paper preset):")
        for k, x in r["scaling"].items():
            print(f"    {k}: {x:8.1f} s")
    if r.get("nrt") is not None:
        print_nrt({r["root"]: r["nrt"]}, top=r.get("top", 8))


def print_nrt(by_tree: dict[str, dict[str, Any]], top: int) -> None:
    print("reference-counting call sites (NRT_incref / NRT_decref in the optimized IR; fresh compile with debug info):")
    for tree, per_variant in by_tree.items():
        for variant, kernels in per_variant.items():
            print(f"  {tree} — {variant}:")
            if "error" in kernels:
                print(f"    failed: {kernels['error']}")
                continue
            for k, d in kernels.items():
                if d["sites"] is None:
                    print(f"    {k}: not compiled by this preset")
                    continue
                print(f"    {k}: {d['sites']} sites over {d['signatures']} signature(s), "
                      f"{d.get('sites_without_line', 0)} of them without a source line")
                for line, n in list(d["by_line"].items())[:top]:
                    print(f"        {n:5d}  {line}")


# --------------------------------------------------------------------------- A/B

AB_ROWS = (("F µs", "F_us", "{:.3f}"), ("RHS µs", "rhs_us", "{:.2f}"), ("RHS ×F", "rhs_xF", "{:.1f}"),
           ("kernel µs/step", "kernel_us_per_step", "{:.2f}"), ("kernel ×F", "kernel_per_step_xF", "{:.1f}"),
           ("advance µs/step", "advance_us_per_step", "{:.2f}"), ("advance ×F", "advance_per_step_xF", "{:.1f}"),
           ("Python µs/step", "overhead_us_per_step", "{:.2f}"), ("Python ×F", "overhead_per_step_xF", "{:.1f}"),
           ("RTF", "rtf", "{:.4f}"), ("RTF @ F=0.54µs", "rtf_at_F_ref", "{:.4f}"),
           ("alloc/chunk", "alloc_per_chunk", "{:.0f}"), ("alloc/step", "alloc_per_step", "{:.3f}"),
           ("MemInfo/chunk", "mi_alloc_per_chunk", "{:.0f}"))


def run_child(root: Path, variant: str, args: argparse.Namespace, scaling_too: bool) -> dict[str, Any]:
    """One subprocess of this script on tree ``root``: one variant, one repeat, its own F."""
    fd, path = tempfile.mkstemp(prefix="realtime_ab_", suffix=".json")
    os.close(fd)
    try:
        cmd = [sys.executable, str(SCRIPT), "--json", path, "--only", variant, "--repeats", "1",
               "--seconds", repr(args.seconds)]
        if args.floor:
            cmd += ["--floor", str(Path(args.floor).resolve())]
        if scaling_too:
            cmd += ["--scaling", "--scaling-seconds", repr(args.scaling_seconds)]
        tic = time.perf_counter()
        p = subprocess.run(cmd, env={**os.environ, "ROTOR_RIG_ROOT": str(root)}, capture_output=True, text=True,
                           check=False)
        wall = time.perf_counter() - tic
        if p.returncode != 0:
            return {"error": f"exit {p.returncode}: {p.stderr.strip()[-2000:]}", "command": cmd, "process_wall_s": wall}
        r = json.loads(Path(path).read_text())
        r["command"] = cmd
        r["process_wall_s"] = wall
        return r
    finally:
        os.unlink(path)


def ab(args: argparse.Namespace) -> dict[str, Any]:
    trees = {"after": ROOT, "before": Path(args.ab).resolve()}
    if not (trees["before"] / "rotor_rig").is_dir():
        raise SystemExit(f"--ab {args.ab}: no rotor_rig package there")
    rounds: list[dict[str, Any]] = []
    names = selected(args)
    for i in range(args.repeats):
        order = ("after", "before") if i % 2 == 0 else ("before", "after")   # ABBA: a linear drift cancels
        for j, name in enumerate(names):
            for tree in order:
                r = run_child(trees[tree], name, args, scaling_too=args.scaling and j == 0)
                rounds.append({"round": i, "variant": name, "tree": tree, "result": r})
                if "error" in r:
                    print(f"round {i + 1}/{args.repeats} {name:8s} {tree:6s}: FAILED {r['error'][-300:]}",
                          file=sys.stderr, flush=True)
                    continue
                s = r["variants"][name]["summary"]
                fl = f", F {s['F_us']:.3f} µs" if "F_us" in s else ""
                print(f"round {i + 1}/{args.repeats} {name:8s} {tree:6s}: RTF {s['rtf']:.4f}, "
                      f"{s['advance_us_per_step']:.2f} µs/step{fl} ({r['process_wall_s']:.0f} s)", file=sys.stderr,
                      flush=True)
    summary: dict[str, dict[str, dict[str, float]]] = {}
    for name in names:
        summary[name] = {}
        for tree in trees:
            per = [x["result"]["variants"][name]["summary"] for x in rounds
                   if x["variant"] == name and x["tree"] == tree and "error" not in x["result"]]
            keys = {k for p in per for k in p}
            summary[name][tree] = {k: _median(p.get(k) for p in per) for k in sorted(keys)}
            summary[name][tree]["rounds"] = len(per)
    out: dict[str, Any] = {"mode": "ab", "trees": {k: str(v) for k, v in trees.items()}, "rounds": rounds,
                           "summary": summary, "seconds": args.seconds, "repeats": args.repeats}
    scal = {tree: [x["result"]["scaling"] for x in rounds if x["tree"] == tree and x["result"].get("scaling")]
            for tree in trees}
    if any(scal.values()):
        out["scaling"] = {tree: {k: statistics.median(s[k] for s in v) for k in v[0]} for tree, v in scal.items()
                          if v}
    if args.nrt:
        out["nrt"] = {}
        for tree, root in trees.items():
            out["nrt"][tree] = {}
            for name in names:
                print(f"[{root}] reference-counting sites, {name} (fresh compile) ...", file=sys.stderr, flush=True)
                out["nrt"][tree][name] = nrt_sites(root, name)
    return out


def print_ab(r: dict[str, Any], top: int) -> None:
    t = r["trees"]
    print(f"A/B: before = {t['before']}, after = {t['after']}; one core, 3600 rpm, spall on; {r['seconds']:g} s "
          f"simulated per run, {r['repeats']} rounds (one subprocess per tree, variant and round, ABBA order); "
          "medians over rounds, every ×F against that process's own F")
    for name, per in r["summary"].items():
        fs = {tree: [f"{x['result']['variants'][name]['summary']['F_us']:.3f}" for x in r["rounds"]
                     if x["variant"] == name and x["tree"] == tree and "error" not in x["result"]
                     and "F_us" in x["result"]["variants"][name]["summary"]] for tree in ("before", "after")}
        print(f"\n{name} ({per['before'].get('rounds', 0)} + {per['after'].get('rounds', 0)} rounds; F per process µs: "
              f"before [{', '.join(fs['before'])}], after [{', '.join(fs['after'])}])")
        print(f"    {'':18s} {'before':>10s} {'after':>10s} {'after/before':>12s}")
        for label, key, fmt in AB_ROWS:
            b, a = per["before"].get(key), per["after"].get(key)
            if b is None and a is None:
                continue
            ratio = f"{a / b:12.3f}" if a is not None and b else f"{'':12s}"
            print(f"    {label:18s} {fmt.format(b) if b is not None else '—':>10s} "
                  f"{fmt.format(a) if a is not None else '—':>10s} {ratio}")
    if r.get("scaling"):
        print("\nwall seconds per simulated second (paper preset), before → after:")
        b, a = r["scaling"].get("before", {}), r["scaling"].get("after", {})
        for k in a or b:
            print(f"    {k}: {b.get(k, float('nan')):8.1f} s → {a.get(k, float('nan')):8.1f} s")
    if r.get("nrt"):
        print()
        print_nrt({f"{tree} ({t[tree]})": v for tree, v in r["nrt"].items()}, top)


# --------------------------------------------------------------------------- main

def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=1.0, help="simulated seconds per run")
    ap.add_argument("--repeats", type=int, default=3, help="runs per variant (with --ab: rounds)")
    ap.add_argument("--only", nargs="*", default=None, choices=VARIANTS, help="variants to run (default: all)")
    ap.add_argument("--floor", metavar="PATH", help="the contact-floor script (a jitted loop over 64 contacts; "
                    "its global dt: seconds per iteration)")
    ap.add_argument("--ab", metavar="BASELINE_ROOT", help="compare with the tree at BASELINE_ROOT, side by side")
    ap.add_argument("--nrt", action="store_true", help="also count reference-counting call sites (minutes)")
    ap.add_argument("--top", type=int, default=8, help="source lines shown per kernel with --nrt")
    ap.add_argument("--json", metavar="PATH", help="write every number to this file")
    ap.add_argument("--scaling", action="store_true", help="also the cost against balls and ring orders")
    ap.add_argument("--scaling-seconds", type=float, default=0.05, help="simulated seconds per scaling point")
    ap.add_argument("--nrt-worker", metavar="VARIANT", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.nrt_worker:
        if not args.json:
            ap.error("--nrt-worker needs --json")
        nrt_worker(args.nrt_worker, args.json)
        return
    if args.ab:
        result = ab(args)
        print_ab(result, args.top)
    else:
        result = run_all(args)
        result["top"] = args.top
        print_result(result)
    result["argv"] = sys.argv
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
