"""The configuration as commented YAML: what ``biped config`` prints and run folders keep."""

from __future__ import annotations

import dataclasses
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
                text = yaml.safe_dump(to_dict(value), default_flow_style=True, width=1000)
                text = text.strip().removesuffix("...").strip()
                lines.append(f"{pad}{f.name}: {text}{comment}")

    emit(cfg, 0)
    return "\n".join(lines) + "\n"
