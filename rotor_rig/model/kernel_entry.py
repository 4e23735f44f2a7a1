"""A jitted kernel called from Python without numba's per-call type dispatch (docs/engine.md §8).

numba's dispatcher works out the type of every argument at every call to find the compiled
version: for the right-hand sides, whose model is a named tuple of some forty arrays and the
bearings' parameter tuples, that takes 30 µs — more than the right-hand side itself. The
reference solver and the static start call them from Python hundreds of thousands of times.
:class:`KernelEntry` dispatches once per model object (through numba, compiling or loading as
usual) and from then on calls the compiled version it found straight through its entry point,
which is what the dispatcher calls after its lookup: the same machine code, the same results.

It is only right while the arguments keep the types of that first call: the caller hands over
its model and buffers as the ``key`` (objects it owns and rebuilds, never mutates in type),
and its scalars and state in fixed types (:func:`~rotor_rig.model.system_model.kernel_time_state`,
``float()``/``bool()``): a new key dispatches again.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

__all__ = ["KernelEntry"]


class KernelEntry:
    """``entry(key, *args)``: ``kernel(*args)``, dispatched by numba only when ``key`` (a tuple of
    the objects whose types fix the signature, compared by identity) is not the last call's.

    Parameters
    ----------
    kernel
        A numba ``njit`` dispatcher.
    """

    def __init__(self, kernel: Any) -> None:
        self.kernel = kernel
        self._key: tuple = ()
        self._entry: Callable[..., Any] | None = None

    def __call__(self, key: tuple, *args: Any) -> Any:
        if self._entry is not None and len(key) == len(self._key) and all(
                a is b for a, b in zip(key, self._key, strict=True)):
            return self._entry(*args)
        result = self.kernel(*args)   # numba's dispatch: compiles or loads this signature
        found = self.kernel.overloads.get(tuple(self.kernel.typeof_pyval(a) for a in args))
        self._entry = None if found is None else found.entry_point   # not found: numba's dispatch each time
        self._key = key
        return result
