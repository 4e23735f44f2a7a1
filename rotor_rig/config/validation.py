"""The generic validator of the scenario schema: every dataclass field carries its own rule
(type, range, unit) in ``field(metadata=…)``; :func:`build` checks a plain mapping against
a dataclass, field by field, and calls the dataclass's own ``check(path)`` for the rules
that join several fields. Every error names the key path, the offending value and what is
allowed::

    rotor.shaft.diameter = -0.015: must be > 0 (m)

Nothing is clamped and nothing is defaulted.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import math
import typing
from dataclasses import field
from typing import Any, Literal, get_args, get_origin

__all__ = ["ConfigError", "build", "num", "plain_data"]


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
    x = float(value)
    gt, ge, lt, le = rule.get("gt"), rule.get("ge"), rule.get("lt"), rule.get("le")
    if ((gt is not None and not x > gt) or (ge is not None and not x >= ge)
            or (lt is not None and not x < lt) or (le is not None and not x <= le)):
        hint = f"; {rule['hint']}" if rule.get("hint") else ""
        raise ConfigError(path, value, f"must be {_range_text(rule)} ({rule['unit']}){hint}")
    return tp(value)


@functools.cache
def _kind(tp: Any) -> str:
    """What a field's type asks :func:`_convert` to do, once per type."""
    if _is_dataclass_type(tp):
        return "section"
    origin = get_origin(tp)
    if origin is Literal:
        return "choice"
    if origin is tuple:
        return "list"
    if tp is bool:
        return "flag"
    if tp is str:
        return "text"
    if tp in (int, float):
        return "number"
    return "unsupported"


def _convert(path: str, value: Any, tp: Any, rule: dict[str, Any]) -> Any:
    kind = _kind(tp)
    if kind == "number":
        return _check_number(path, value, tp, rule)
    if kind == "section":
        return build(path, value, tp)
    if kind == "choice":
        choices = get_args(tp)
        if value not in choices:
            raise ConfigError(path, value, "must be one of " + ", ".join(map(str, choices)))
        return value
    if kind == "list":
        args = get_args(tp)
        if not isinstance(value, (list, tuple)):
            raise ConfigError(path, value, "must be a list")
        want = rule.get("length") or (len(args) if args[-1] is not Ellipsis else None)
        if want is not None and len(value) != want:
            raise ConfigError(path, value, f"must be a list of {want} items")
        item_tp = args[0]
        return tuple(_convert(f"{path}[{i}]", v, item_tp, rule) for i, v in enumerate(value))
    if kind == "flag":
        if not isinstance(value, bool):
            raise ConfigError(path, value, "must be true or false")
        return value
    if kind == "text":
        if not isinstance(value, str):
            raise ConfigError(path, value, "must be a string")
        return value
    raise TypeError(f"unsupported config type {tp!r} at {path}")  # pragma: no cover - schema bug


@functools.cache
def _type_hints(cls: type) -> dict[str, Any]:
    """``typing.get_type_hints`` of a config dataclass, once per class (a sweep of 10 000 runs
    builds 210 000 sections: evaluating the annotations each time was half its planning time)."""
    return typing.get_type_hints(cls)


@functools.cache
def _fields(cls: type) -> tuple[tuple[str, Any, dict[str, Any]], ...]:
    """Each field of a config dataclass as (name, type, rule), once per class."""
    hints = _type_hints(cls)
    return tuple((f.name, hints[f.name], dict(f.metadata) or _rule()) for f in dataclasses.fields(cls))


def build(path: str, data: Any, cls: type) -> Any:
    fields = _fields(cls)
    if not isinstance(data, dict):
        raise ConfigError(path or "<top level>", data, f"must be a mapping with keys {', '.join(f[0] for f in fields)}")
    if len(data) != len(fields) or not all(name in data for name, _, _ in fields):
        names = [f[0] for f in fields]
        for key in data:
            if key not in names:
                raise ConfigError(f"{path}.{key}" if path else str(key), data[key],
                                  f"unknown key; allowed keys: {', '.join(names)}")
    values = {}
    prefix = f"{path}." if path else ""
    for name, tp, rule in fields:
        key_path = prefix + name
        if name not in data:
            raise ConfigError(key_path, _MISSING, "required key is missing")
        values[name] = _convert(key_path, data[name], tp, rule)
    obj = cls(**values)
    check = getattr(obj, "check", None)
    if check is not None:
        check(path)
    return obj


_LEAVES = frozenset((float, int, str, bool, type(None)))


@functools.cache
def _field_names(cls: type) -> tuple[str, ...] | None:
    """A dataclass's field names, once per class (None: not a dataclass)."""
    return tuple(f.name for f in dataclasses.fields(cls)) if dataclasses.is_dataclass(cls) else None


def plain_data(obj: Any) -> Any:
    """The plain-data form of what :func:`build` made (what it reads back): the result of
    ``dataclasses.asdict`` — sections as dicts, tuples as tuples, lists as lists —, made
    without its deep copy of every leaf (a config's leaves are numbers, strings and flags;
    anything else is deep-copied as ``asdict`` does). A sweep of 10 000 runs hashes and edits
    20 000 configs: ``asdict`` was 40 % of its planning time."""
    cls = type(obj)
    if cls in _LEAVES:
        return obj
    names = _field_names(cls)
    if names is not None:
        return {name: plain_data(getattr(obj, name)) for name in names}
    if isinstance(obj, tuple):
        items = [plain_data(v) for v in obj]
        return type(obj)(*items) if hasattr(obj, "_fields") else type(obj)(items)
    if isinstance(obj, list):
        return [plain_data(v) for v in obj]
    if isinstance(obj, dict):
        return type(obj)((plain_data(k), plain_data(v)) for k, v in obj.items())
    return copy.deepcopy(obj)
