"""The generic validator of the scenario schema: every dataclass field carries its own rule
(type, range, unit) in ``field(metadata=…)``; :func:`build` checks a plain mapping against
a dataclass, field by field, and calls the dataclass's own ``check(path)`` for the rules
that join several fields. Every error names the key path, the offending value and what is
allowed::

    rotor.shaft.diameter = -0.015: must be > 0 (m)

Nothing is clamped and nothing is defaulted.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import typing
from dataclasses import field
from typing import Any, Literal, get_args, get_origin

__all__ = ["ConfigError", "build", "num"]


class ConfigError(ValueError):
    """A configuration value is missing, unknown, of the wrong type or out of range."""

    def __init__(self, path: str, value: Any, allowed: str) -> None:
        self.path, self.value, self.allowed = path, value, allowed
        shown = "<missing>" if value is _MISSING else repr(value)
        super().__init__(f"{path} = {shown}: {allowed}")


_MISSING = object()


def _rule(unit: str = "-", *, gt: float | None = None, ge: float | None = None,
          lt: float | None = None, le: float | None = None, length: int | None = None,
          doc: str = "", hint: str = "") -> dict[str, Any]:
    """``hint`` is appended to a range error (e.g. how a numbering counts)."""
    return {"unit": unit, "gt": gt, "ge": ge, "lt": lt, "le": le, "length": length, "doc": doc, "hint": hint}


def num(unit: str = "-", **kw: Any) -> Any:
    """A required field with a range rule (see :func:`_rule`)."""
    return field(metadata=_rule(unit, **kw))


def _is_dataclass_type(tp: Any) -> bool:
    return isinstance(tp, type) and dataclasses.is_dataclass(tp)


def _range_text(rule: dict[str, Any]) -> str:
    parts = [f"{word} {rule[key]}" for key, word in (("gt", ">"), ("ge", "≥"), ("lt", "<"), ("le", "≤"))
             if rule.get(key) is not None]
    return " and ".join(parts)


def _check_number(path: str, value: Any, tp: type, rule: dict[str, Any]) -> float | int:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(path, value, f"must be a {'integer' if tp is int else 'number'} ({rule['unit']})")
    if tp is int and not isinstance(value, int):
        raise ConfigError(path, value, "must be an integer")
    if not math.isfinite(value):
        raise ConfigError(path, value, "must be finite")
    ok = all(bound is None or op(float(value), float(bound)) for bound, op in (
        (rule.get("gt"), float.__gt__), (rule.get("ge"), float.__ge__),
        (rule.get("lt"), float.__lt__), (rule.get("le"), float.__le__)))
    if not ok:
        hint = f"; {rule['hint']}" if rule.get("hint") else ""
        raise ConfigError(path, value, f"must be {_range_text(rule)} ({rule['unit']}){hint}")
    return tp(value)


def _convert(path: str, value: Any, tp: Any, rule: dict[str, Any]) -> Any:
    origin = get_origin(tp)
    if _is_dataclass_type(tp):
        return build(path, value, tp)
    if origin is Literal:
        choices = get_args(tp)
        if value not in choices:
            raise ConfigError(path, value, "must be one of " + ", ".join(map(str, choices)))
        return value
    if origin is tuple:
        args = get_args(tp)
        if not isinstance(value, (list, tuple)):
            raise ConfigError(path, value, "must be a list")
        want = rule.get("length") or (len(args) if args[-1] is not Ellipsis else None)
        if want is not None and len(value) != want:
            raise ConfigError(path, value, f"must be a list of {want} items")
        item_tp = args[0]
        return tuple(_convert(f"{path}[{i}]", v, item_tp, rule) for i, v in enumerate(value))
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(path, value, "must be true or false")
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(path, value, "must be a string")
        return value
    if tp in (int, float):
        return _check_number(path, value, tp, rule)
    raise TypeError(f"unsupported config type {tp!r} at {path}")  # pragma: no cover - schema bug


@functools.cache
def _type_hints(cls: type) -> dict[str, Any]:
    """``typing.get_type_hints`` of a config dataclass, once per class (a sweep of 10 000 runs
    builds 210 000 sections: evaluating the annotations each time was half its planning time)."""
    return typing.get_type_hints(cls)


def build(path: str, data: Any, cls: type) -> Any:
    names = [f.name for f in dataclasses.fields(cls)]
    if not isinstance(data, dict):
        raise ConfigError(path or "<top level>", data, f"must be a mapping with keys {', '.join(names)}")
    hints = _type_hints(cls)
    for key in data:
        if key not in names:
            raise ConfigError(f"{path}.{key}" if path else str(key), data[key],
                              f"unknown key; allowed keys: {', '.join(names)}")
    values = {}
    prefix = f"{path}." if path else ""
    for f in dataclasses.fields(cls):
        key_path = prefix + f.name
        if f.name not in data:
            raise ConfigError(key_path, _MISSING, "required key is missing")
        values[f.name] = _convert(key_path, data[f.name], hints[f.name], dict(f.metadata) or _rule())
    obj = cls(**values)
    check = getattr(obj, "check", None)
    if check is not None:
        check(path)
    return obj


