"""The configuration as commented YAML: what ``biped config`` prints and run folders keep."""

from __future__ import annotations

import dataclasses
import functools
from typing import Any

import yaml

from biped_cli.config.schema import Config, to_dict
from biped_cli.config.walk import PerTrajectory


def dump_yaml(cfg: Config) -> str:
    """The config as commented YAML: help text and thesis source beside every value."""
    lines = ["# biped configuration. Every value: what it is; [where the default comes from]."]

    def emit(obj: Any, indent: int) -> None:
        pad = "  " * indent
        for f in dataclasses.fields(obj):
            value = getattr(obj, f.name)
            note = f.metadata.get("help", "")
            src = f.metadata.get("source")
            comment = f"  # {note} [{src}]" if src else (f"  # {note}" if note else "")
            if isinstance(value, PerTrajectory):
                flow = yaml.safe_dump(to_dict(value), default_flow_style=True, sort_keys=False)
                lines.append(f"{pad}{f.name}: {flow.strip()}{comment}")  # a mapping of numbers
            elif dataclasses.is_dataclass(value):
                empty = " {}" if not dataclasses.fields(value) else ""
                lines.append(f"{pad}{f.name}:{empty}{comment}")
                emit(value, indent + 1)
            elif isinstance(value, dict):
                lines.append(f"{pad}{f.name}:{comment}")
                for name, sub in value.items():
                    flow = yaml.safe_dump(to_dict(sub), default_flow_style=True, width=1000)
                    lines.append(f"{pad}  {name}: {flow.strip()}")
            else:
                lines.append(f"{pad}{f.name}: {_scalar(value)}{comment}")

    emit(cfg, 0)
    return "\n".join(lines) + "\n"


def _scalar(value: Any) -> str:
    """``value`` (a number, string, bool, None or a tuple of them) as flow-style YAML.

    Memoized on the value's type and repr: a walk study names each of its run folders by a
    hash of this dump, and PyYAML takes ~0.2 ms a value, ~50 ms a config (repr, not the value
    alone, tells ``(1, 2.0)`` from ``(1.0, 2)``, which compare equal).
    """
    try:
        return _scalar_memo(type(value), repr(value), value)
    except TypeError:  # unhashable (a list): not memoized
        return _scalar_text(value)


@functools.lru_cache(maxsize=4096)
def _scalar_memo(kind: type, text: str, value: Any) -> str:
    return _scalar_text(value)


def _scalar_text(value: Any) -> str:
    text = yaml.safe_dump(to_dict(value), default_flow_style=True, width=1000)
    return text.strip().removesuffix("...").strip()
