"""Helpers the tests share: paths, config edits, the reference-solver comparisons, and the
ROS 2 command lines of an installed package (docs/ros2.md §2)."""

from __future__ import annotations

import contextlib
import copy
import dataclasses as dc
import io
import os
import shlex
import subprocess
import sys
import traceback
from collections.abc import Callable
from pathlib import Path

__all__ = ["PAPER_YAML", "REPO", "TAG_VARIABLE", "fast_and_reference", "installed_env", "make_config",
           "power_balance_error", "radau", "ros2_run_command", "run_in_process", "tagged_processes", "with_damage"]

REPO = Path(__file__).resolve().parents[1]
PAPER_YAML = REPO / "config" / "paper.yaml"
TAG_VARIABLE = "ROTOR_RIG_TEST_TAG"   # set in a test's environment: every process it starts inherits it


def tagged_processes(tag: str) -> dict[int, str]:
    """{pid: command line} of the live (not zombie) processes whose environment holds
    ``ROTOR_RIG_TEST_TAG=tag``: what one test started, and what those started in turn (Ray's
    daemons and workers, a sweep's guard in its own session), and nothing of another suite's
    or a user's sweep on the same machine."""
    mark = f"{TAG_VARIABLE}={tag}".encode()
    found = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit() or int(entry) == os.getpid():
            continue
        try:
            state = Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()[0]
            if state != "Z" and mark in Path(f"/proc/{entry}/environ").read_bytes().split(b"\0"):
                found[int(entry)] = Path(f"/proc/{entry}/cmdline").read_bytes().replace(b"\0", b" ").decode(
                    errors="replace")[:100]
        except (OSError, IndexError):
            continue
    return found


def make_config(data: dict, **edits):
    """Config from a dict with dotted-path edits, e.g. make_config(d, **{"rotor.shaft.modal_damping": 0})."""
    from rotor_rig.config import config_from_dict

    data = copy.deepcopy(data)
    for path, value in edits.items():
        node = data
        keys = path.split(".")
        for k in keys[:-1]:
            node = node[int(k)] if isinstance(node, list) else node[k]
        node[keys[-1]] = value
    return config_from_dict(data)


def with_damage(cfg, **changes):
    """``cfg`` with fields of its ``damage`` section changed, e.g. ``with_damage(cfg, enabled=True)``."""
    return dc.replace(cfg, damage=dc.replace(cfg.damage, **changes))


def installed_env(install: Path) -> dict[str, str]:
    """Environment for ``bash -c 'source install/setup.bash && …'``: the venv's ROS 2 as the
    underlay (AMENT_PREFIX_PATH = venv), without the source tree on the path."""
    env = dict(os.environ)
    env["AMENT_PREFIX_PATH"] = str(Path(sys.prefix))
    env.pop("PYTHONPATH", None)
    return env


def ros2_run_command(install: Path, package: str, executable: str, *args: str) -> list[str]:
    """``source install/setup.bash && ros2 run PACKAGE EXECUTABLE ARGS`` (test/ros2run.py)."""
    ros2run = Path(__file__).resolve().parent / "ros2run.py"
    line = " ".join(shlex.quote(a) for a in (sys.executable, str(ros2run), package, executable, *args))
    return ["bash", "-c", f'source "{install}/setup.bash" && exec {line}']


def power_balance_error(system, y0, res) -> float:
    """max over the samples of |E(t) − E(0) − (W_in − W_diss)| / max(W_in, W_diss) of a
    reference solution ``res`` from ``y0`` (the systems' energy and work accounting)."""
    e0 = system.energy(0.0, y0)
    worst = 0.0
    for i in range(1, res.t.size):
        y = res.y[:, i]
        w_in, w_d = system.work_in(y), system.work_dissipated(y)
        worst = max(worst, abs(system.energy(res.t[i], y) - e0 - (w_in - w_d)) / max(w_in, w_d))
    return worst


def radau(system, y0, t_end: float, t_eval=None, rtol: float = 1e-8):
    """The stiff reference: SciPy Radau on ``system.rhs`` from ``y0`` at t = 0 to ``t_end``
    (samples at ``t_eval``, default the solver's steps), relative tolerance ``rtol``, absolute
    1e-8 of each state's scale (``system.state_scale()``); the Jacobian the scaled forward
    differences of ``rotor_rig.engine.reference``, in one compiled call for the assembled
    systems (``reference_jacobian.py``: the same matrix)."""
    from reference_jacobian import compiled_fd_jacobian

    from rotor_rig.engine.reference import integrate_reference

    sc = system.state_scale()
    return integrate_reference(system.rhs, y0, t_end, t_eval=t_eval, method="Radau", rtol=rtol,
                               atol=1e-8 * sc, scale=sc, jac=compiled_fd_jacobian(system, sc))


def fast_and_reference(engine, window: float, n_out: int = 40):
    """The engine's states at n_out + 1 instants over ``window`` from its present state, and
    SciPy Radau (rtol 1e-8) over the same window from the same state: (fast, reference)."""
    import numpy as np

    from rotor_rig.engine.reference import integrate_reference

    sysm = engine.system
    y0, t0 = engine.y.copy(), engine.t
    n = round(window / n_out / engine.h)
    fast = [y0.copy()]
    for _ in range(n_out):
        engine.advance(n * engine.h)
        fast.append(engine.y.copy())
    t_eval = np.arange(n_out + 1) * n * engine.h
    sc = sysm.state_scale()
    ref = integrate_reference(lambda t, y: sysm.rhs(t0 + t, y), y0, t_eval[-1], method="Radau", rtol=1e-8,
                              atol=1e-8 * sc, scale=sc, t_eval=t_eval)
    return np.array(fast).T, ref


def run_in_process(main: Callable[[], int | None], program: str, *args: str | Path) -> subprocess.CompletedProcess:
    """``main()`` of a program as its command line would run it, in this process: ``sys.argv``
    set, stdout and stderr captured, an exit (a return value or ``SystemExit``) as the exit
    code, an uncaught exception as the traceback on stderr and exit 1, as the interpreter ends a
    program. For a program's many bad-input cases, whose cost as subprocesses is the interpreter
    and its imports each time; each program keeps one case as a real subprocess."""
    out, err = io.StringIO(), io.StringIO()
    argv = [program, *map(str, args)]
    saved = sys.argv
    sys.argv = argv
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main()
            except SystemExit as exc:
                code = exc.code
            except Exception:   # what the interpreter prints for an uncaught exception
                traceback.print_exc()
                code = 1
    finally:
        sys.argv = saved
    if code is None:
        code = 0
    elif not isinstance(code, int):   # SystemExit("message"): the message on stderr, exit 1
        print(code, file=err)
        code = 1
    return subprocess.CompletedProcess(argv, code, out.getvalue(), err.getvalue())

