"""How the report prints a number."""

from __future__ import annotations

import numpy as np


def fmt(x: float | None) -> str:
    """A number as the report prints it: integers plain, others to 4 significant digits."""
    if x is None or (isinstance(x, float) and np.isnan(x)):
        return "–"
    if float(x).is_integer() and abs(x) < 1e6:
        return str(int(x))
    return f"{x:.4g}"
