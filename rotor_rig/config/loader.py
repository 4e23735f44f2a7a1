"""Scenario files: read a YAML file, validate it against the schema, return the frozen
:class:`~rotor_rig.config.schema.RigConfig`; edits by dotted key, validated the same way.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path
from typing import Any

import yaml

from .scenario_expansion import expand, stated_form
from .schema import RigConfig
from .validation import ConfigError, build, plain_data

__all__ = ["config_from_dict", "config_to_dict", "default_config_path", "load_config", "parse_changes", "read_scenario",
           "read_yaml", "with_changes"]


class _Loader(yaml.SafeLoader):
    """SafeLoader that also reads ``1e9`` / ``2.5e-3`` as floats (YAML 1.2 style; PyYAML's
    YAML 1.1 resolver would return the string '1e9')."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?(?:[eE][-+]?[0-9]+)$
                 |^[-+]?(?:[0-9][0-9_]*)\.[0-9_]*$|^[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?$
                 |^[-+]?\.(?:inf|Inf|INF)$|^\.(?:nan|NaN|NAN)$""", re.X),
    list("-+0123456789."))


def config_from_dict(data: Any) -> RigConfig:
    """Validate a parsed YAML document and return the frozen :class:`RigConfig`: its bearing
    geometry from the catalogue and its Hertz constants derived first where it says so
    (``bearing.geometry``, ``contact.stiffness_model``; docs/model.md §3.16)."""
    return build("", expand(data), RigConfig)


def config_to_dict(cfg: RigConfig, sources: bool = True) -> dict[str, Any]:
    """The plain-data form of a config (what :func:`config_from_dict` reads back): every number
    stated, with ``bearing.geometry: stated`` and ``contact.stiffness_model: stated``
    (``sources``; False leaves those two keys out — the numbers alone, as a run's identity is
    hashed)."""
    data = plain_data(cfg)
    return stated_form(data) if sources else data


def with_changes(cfg: RigConfig, **changes: Any) -> RigConfig:
    """A new config with dotted-path edits (``{"damage.depth": 1e-4}``), validated exactly as
    a file is: a bad value raises :class:`ConfigError` naming its key, and ``cfg`` is untouched."""
    data = config_to_dict(cfg)
    for path, value in changes.items():
        node = data
        keys = path.split(".")
        for k in keys[:-1]:
            if not isinstance(node, dict) or k not in node:
                raise ConfigError(path, value, "unknown key")
            node = node[k]
        if not isinstance(node, dict) or keys[-1] not in node:
            raise ConfigError(path, value, "unknown key")
        node[keys[-1]] = value
    return config_from_dict(data)


def parse_changes(items: list[str]) -> dict[str, Any]:
    """``KEY=VALUE`` items (a command line's ``--set``) as dotted-key edits for
    :func:`with_changes`, each VALUE read as YAML (``5``, ``1e-3``, ``true``, ``[0, 60]``,
    ``rosenbrock_w2``); ConfigError for an item without ``=``."""
    changes = {}
    for item in items:
        key, sep, text = item.partition("=")
        if not sep or not key:
            raise ConfigError("--set", item, "must be KEY=VALUE")
        try:
            changes[key] = yaml.load(text, Loader=_Loader)
        except yaml.YAMLError as exc:
            raise ConfigError(key, text, f"is not a YAML value ({' '.join(str(exc).split())})") from None
    return changes


def read_yaml(path: str | Path) -> Any:
    """Parse one YAML file into plain Python data (no validation, no ``base:`` composed: see
    :func:`read_scenario`); ConfigError if unreadable."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError("<file>", str(p), f"cannot be read ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise ConfigError("<file>", str(p), "is not a text file (YAML in UTF-8 expected)") from None
    try:
        data = yaml.load(text, Loader=_Loader)  # a SafeLoader subclass
    except yaml.YAMLError as exc:
        raise ConfigError("<file>", str(p), f"is not valid YAML ({exc})".replace("\n", " ")) from None
    return data


def read_scenario(path: str | Path) -> Any:
    """A scenario file's document with its ``base:`` composed (no validation): a file that
    names ``base: OTHER.yaml`` (a path relative to its own folder) is that file's document —
    itself composed, so bases chain — with this file's keys merged over it, section into
    section; a value that is not a section (a number, a string, a list) replaces the base's
    whole. ConfigError, naming the file that says ``base``, for a base that is not a path,
    cannot be read, is not a scenario, or leads back to a file of the chain (README,
    Configuration)."""
    return _compose(Path(path), ())


def _compose(path: Path, chain: tuple[Path, ...]) -> Any:
    data = read_yaml(path)
    if not isinstance(data, dict) or "base" not in data:
        return data
    own = dict(data)
    ref = own.pop("base")
    where = f"base (in {path})"
    if not isinstance(ref, str) or not ref.strip():
        raise ConfigError(where, ref, "must be the path of a scenario file, relative to this file's folder")
    here = path.resolve()
    target = (here.parent / ref).resolve()
    seen = (*chain, here)
    if target in seen:
        cycle = " → ".join(str(p) for p in (*seen[seen.index(target):], target))
        raise ConfigError(where, ref, f"the bases make a cycle: {cycle}")
    try:
        base = _compose(target, seen)
    except ConfigError as exc:
        if exc.path != "<file>":
            raise
        raise ConfigError(where, ref, f"{exc.value} {exc.allowed}") from None
    if not isinstance(base, dict):
        raise ConfigError(where, ref, f"{target} is not a scenario (a mapping of sections)")
    return _merged(base, own)


def _merged(base: dict[str, Any], own: dict[str, Any]) -> dict[str, Any]:
    """``own`` over ``base``: sections merged key by key, any other value replacing the base's."""
    out = dict(base)
    for key, value in own.items():
        out[key] = _merged(base[key], value) if isinstance(value, dict) and isinstance(base.get(key), dict) else value
    return out


def load_config(path: str | Path) -> RigConfig:
    """Read a scenario file, its ``base:`` composed (:func:`read_scenario`), and validate it
    once; raises :class:`ConfigError` on any bad value."""
    return config_from_dict(read_scenario(path))


def default_config_path(preset: str = "paper") -> Path:
    """``config/<preset>.yaml`` (``paper``: Table 1, the jobs' default; ``live``: the sim
    node's): from the source tree, else from the installed share folder."""
    here = Path(__file__).resolve().parent
    name = f"{preset}.yaml"
    candidates = [here.parents[1] / "config" / name]
    try:
        from ament_index_python.packages import get_package_share_directory
        candidates.append(Path(get_package_share_directory("rotor_rig")) / "config" / name)
    except Exception:
        pass
    candidates.append(Path(sys.prefix) / "share" / "rotor_rig" / "config" / name)
    for c in candidates:
        if c.is_file():
            return c
    return candidates[0]
