"""The ``>>>`` examples in the package's docstrings run as part of the suite: every module of
``rotor_rig`` whose source holds one, found by scanning the package (a new example runs
without a list to keep), each module's examples through :mod:`doctest` as its docstrings
write them (``# doctest: +SKIP`` marks one that is shown, not run)."""

from __future__ import annotations

import doctest
import importlib
from pathlib import Path

import pytest

import rotor_rig

PACKAGE = Path(rotor_rig.__file__).resolve().parent


def _prompts(source: str) -> int:
    """The ``>>>`` prompts in a module's source: one per example."""
    return sum(line.lstrip().startswith(">>>") for line in source.splitlines())


def modules_with_examples() -> dict[str, int]:
    """{dotted module name: its number of ``>>>`` prompts} for every module of the package
    that has any."""
    found = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        n = _prompts(path.read_text(encoding="utf-8"))
        if n:
            parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
            found[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = n
    return found


MODULES = modules_with_examples()


def test_the_scan_finds_the_packages_examples():
    assert "rotor_rig.analysis.features" in MODULES and "rotor_rig.nodes.pacing" in MODULES


# examples known to fail, in code this suite's author may not change; strict: the day one is
# fixed, its XPASS says to drop it here
KNOWN_FAILURES: dict[str, str] = {}   # module: why its examples are expected to fail (strict xfail)


@pytest.mark.parametrize("name", [pytest.param(n, marks=pytest.mark.xfail(reason=KNOWN_FAILURES[n], strict=True))
                                  if n in KNOWN_FAILURES else n for n in sorted(MODULES)])
def test_docstring_examples(name: str):
    """Each example of the module runs and prints what its docstring says; doctest sees every
    prompt of the source (none hidden where doctest does not look, e.g. a jitted kernel's)."""
    module = importlib.import_module(name)
    tests = doctest.DocTestFinder().find(module, name)
    seen = sum(len(t.examples) for t in tests)
    assert seen == MODULES[name], f"doctest finds {seen} of the {MODULES[name]} examples in {name}"
    report: list[str] = []
    runner = doctest.DocTestRunner(verbose=False)
    results = [runner.run(t, out=report.append) for t in tests]
    failed, ran = sum(r.failed for r in results), sum(r.attempted for r in results)
    print(f"\n{name}: {ran} examples run ({failed} failed), {seen - ran} skipped")
    assert failed == 0, "".join(report)
