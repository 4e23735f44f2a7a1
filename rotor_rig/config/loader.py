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

__all__ = ["config_from_dict", "config_to_dict", "default_config_path", "load_config", "parse_changes", "read_yaml",
           "with_changes"]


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
    """Parse a scenario file into plain Python data (no validation); ConfigError if unreadable."""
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


def load_config(path: str | Path) -> RigConfig:
    """Read and validate a scenario file; raises :class:`ConfigError` on any bad value."""
    return config_from_dict(read_yaml(path))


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
