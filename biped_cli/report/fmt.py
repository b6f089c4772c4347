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


_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def fixed(x: float | None, decimals: int) -> str:
    """A measured quantity to a fixed number of decimals, so a column reads at one precision."""
    if x is None or not np.isfinite(x):
        return "–"
    return f"{x:.{decimals}f}"


def sci(x: float | None, digits: int = 3) -> str:
    """A number spanning magnitudes as ``1.91 × 10⁵`` (``digits`` significant digits)."""
    if x is None or not np.isfinite(x):
        return "–"
    if x == 0:
        return "0"
    mantissa, exponent = f"{x:.{digits - 1}e}".split("e")
    return f"{mantissa} × 10{str(int(exponent)).translate(_SUPERSCRIPT)}"
