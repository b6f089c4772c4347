"""Names that become parts of paths or store keys (joints, scenarios), and seeds.

One rule for every such name: 1 to 64 characters from letters, digits, ``_``, ``-`` and ``.``,
starting with a letter or digit — so a name can never climb out of the results folder or
clash with a hidden temporary file.
"""

from __future__ import annotations

import re

NAME_RE = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,63}")
NAME_RULE = "1-64 letters, digits, '_', '-' or '.', starting with a letter or digit"
#: The largest seed: SQLite stores it as a signed 64-bit integer, and a sweep adds to it.
MAX_SEED = 2**63 - 1 - 1_000_000


def name_problems(what: str, name: object) -> list[str]:
    """Problems with a name used in paths or store keys; empty when it is fine."""
    if not isinstance(name, str) or not NAME_RE.fullmatch(name):
        return [f"{what} must be {NAME_RULE}, got {name!r}"]
    return []
