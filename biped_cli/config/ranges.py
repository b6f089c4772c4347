"""Ranges as data: a setting's allowed values live in its dataclass field's metadata.

``ranged(default, help, source, lo=..., hi=...)`` (or ``choices=...``) declares a field and its
range in one place; ``check_ranges`` is the one validator that reads them, for every field of a
section, with messages in the configuration's style (``walk.period_s must be in (0, 10], got
-1``). A tuple field's range holds for each of its items, a mapping's (a small frozen
dataclass of numbers, such as ``walk.stop_aim_m: {tables: .., gait: ..}``) for each of its values.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class Range:
    """Allowed numbers: ``lo`` .. ``hi`` (None: unbounded), each end open or closed."""

    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False

    def holds(self, v: float) -> bool:
        """True when ``v`` is in the range."""
        if self.lo is not None and (v <= self.lo if self.lo_open else v < self.lo):
            return False
        return self.hi is None or (v < self.hi if self.hi_open else v <= self.hi)

    def text(self, whole: bool) -> str:
        """``> 0``, ``>= 1``, ``in 1..50``, ``in (0, 1]``: how a message says the range."""
        lo, hi = _num(self.lo), _num(self.hi)
        if self.hi is None:
            return f"{'>' if self.lo_open else '>='} {lo}"
        if self.lo is None:
            return f"{'<' if self.hi_open else '<='} {hi}"
        if whole and not (self.lo_open or self.hi_open):
            return f"in {lo}..{hi}"
        return f"in {'(' if self.lo_open else '['}{lo}, {hi}{')' if self.hi_open else ']'}"


def _num(v: float | None) -> str:
    return "" if v is None else str(int(v)) if float(v).is_integer() else str(v)


def ranged(default: Any, help: str, source: str, *, lo: float | None = None,
           hi: float | None = None, lo_open: bool = False, hi_open: bool = False,
           choices: tuple[str, ...] | None = None) -> Any:
    """A dataclass field with help text, the source of its default, and its range."""
    meta: dict[str, Any] = {"help": help, "source": source}
    if choices is not None:
        meta["choices"] = tuple(choices)
    if lo is not None or hi is not None:
        meta["range"] = Range(lo, hi, lo_open, hi_open)
    return field(default=default, metadata=meta)


def _choices_text(choices: tuple[str, ...]) -> str:
    if len(choices) == 2:
        return f"{choices[0]} or {choices[1]}"
    return f"one of {', '.join(choices)}"


def check_ranges(section: str, settings: Any) -> list[str]:
    """Problems with every field of ``settings`` that has a range or choices in its metadata."""
    problems = []
    for f in dataclasses.fields(settings):
        value, where = getattr(settings, f.name), f"{section}.{f.name}"
        choices, rng = f.metadata.get("choices"), f.metadata.get("range")
        if choices is not None and value not in choices:
            problems.append(f"{where} must be {_choices_text(choices)}, got {value!r}")
        if rng is None:
            continue
        if dataclasses.is_dataclass(value):  # a mapping: each value, named by its key
            items = {k.name: getattr(value, k.name) for k in dataclasses.fields(value)}
            problems += [f"{where}.{k} must be {rng.text(isinstance(v, int))}, got {v}"
                         for k, v in items.items() if not rng.holds(v)]
            continue
        items = value if isinstance(value, tuple) else (value,)
        whole = all(isinstance(v, int) for v in items)
        if not all(rng.holds(v) for v in items):
            each = " each" if isinstance(value, tuple) else ""
            shown = list(value) if isinstance(value, tuple) else value
            problems.append(f"{where} must be {rng.text(whole)}{each}, got {shown}")
    return problems


def unranged(settings_class: type) -> list[str]:
    """Fields of a settings class with neither a range nor choices (booleans need none)."""
    hints = {f.name: f.type for f in dataclasses.fields(settings_class)}
    return [f.name for f in dataclasses.fields(settings_class)
            if "range" not in f.metadata and "choices" not in f.metadata
            and hints[f.name] not in (bool, "bool")]
