"""Spreadsheets written fast: the one way every workbook of a run or a walk is written.

xlsxwriter builds a workbook of up to ``IN_MEMORY_CELLS`` cells in memory (about 260 bytes a
cell at its peak) and zips it without a temporary file; a bigger one is written in its
constant-memory mode, each row to a temporary file as it comes, which costs two file creations
per sheet but memory of one row. Either is several times faster than openpyxl's write-only mode
for the same cells (``benchmarks/bench_learn.py``), and the files read the same. Numbers are
written with 16
significant digits (openpyxl's precision too), NaN and None as empty cells. Every sheet has its
header row frozen and its columns sized to their content; a header may carry a note (a cell
comment) and a wide sheet prints landscape, one page wide, its header on every page.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

from xlsxwriter import Workbook
from xlsxwriter.exceptions import FileCreateError

from biped_cli.atomic import atomic_path

WIDTH_MIN, WIDTH_MAX = 6, 40  # characters; long texts wrap no further than this
IN_MEMORY_CELLS = 1_000_000  # ~0.26 GB at the peak; a default run's workbook has ~0.1 M
NOTE_AUTHOR = "biped"


@contextmanager
def workbook(path: Path, cells: int = 0) -> Iterator[Workbook]:
    """A workbook of about ``cells`` cells, written atomically to ``path`` when the block ends
    without an error (in memory up to ``IN_MEMORY_CELLS``, row by row beyond)."""
    mode = "in_memory" if cells <= IN_MEMORY_CELLS else "constant_memory"
    with atomic_path(path) as tmp:
        wb = Workbook(str(tmp), {mode: True})
        yield wb
        try:
            wb.close()
        except FileCreateError as exc:  # a disk fault: the OSError, for atomic_path to name
            raise exc.args[0] from None


def shown(value) -> str:
    """How a cell shows its value, for its column's width: floats as Excel's General format."""
    if value is None:
        return ""
    if value.__class__ is float:
        return "" if math.isnan(value) else f"{value:.10g}"
    return str(value)


def column_widths(rows: Iterable[Sequence]) -> list[int]:
    """Each column's width in characters: its longest shown value + 2, within the bounds."""
    longest: list[int] = []
    for row in rows:
        if len(row) > len(longest):
            longest += [0] * (len(row) - len(longest))
        for i, v in enumerate(row):
            if v is not None:
                n = len(shown(v))
                if n > longest[i]:
                    longest[i] = n
    return [min(WIDTH_MAX, max(WIDTH_MIN, n + 2)) for n in longest]


def add_sheet(wb: Workbook, title: str, headers: Sequence[str], rows: Sequence[Sequence],
              notes: dict[str, str] | None = None, wide: bool = False,
              widths: Sequence[int] | None = None) -> None:
    """One sheet: ``headers`` (frozen, each note as its cell's comment), then ``rows``.

    Columns are sized by ``column_widths`` unless ``widths`` gives them; ``wide`` sets the
    print layout for a sheet too wide for a portrait page.
    """
    ws = wb.add_worksheet(title)
    ws.freeze_panes(1, 0)
    widths = list(widths if widths is not None else column_widths([headers, *rows]))
    first = 0
    for i in range(1, len(widths) + 1):  # one call per run of equal widths
        if i == len(widths) or widths[i] != widths[first]:
            ws.set_column(first, i - 1, widths[first])
            first = i
    if wide:
        ws.set_landscape()
        ws.fit_to_pages(1, 0)  # one page wide, as many tall as it takes
        ws.repeat_rows(0)
    notes = notes or {}
    for c, h in enumerate(headers):
        ws.write_string(0, c, h)
        if h in notes:
            ws.write_comment(0, c, notes[h], {"author": NOTE_AUTHOR})
    write_rows(ws, rows, first_row=1)


def write_rows(ws, rows: Iterable[Sequence], first_row: int = 0) -> None:
    """Write ``rows`` from ``first_row`` down: numbers, texts and booleans; None/NaN empty."""
    number = ws._write_number  # write_number less its A1-notation wrapper: the hot loop
    for r, row in enumerate(rows, first_row):
        for c, v in enumerate(row):
            kind = v.__class__
            if kind is float:
                if v - v == 0:  # finite; NaN and infinities stay empty cells
                    number(r, c, v)
            elif kind is int:
                number(r, c, v)
            elif v is not None:
                _write_other(ws, r, c, v)


def _write_other(ws, r: int, c: int, v) -> None:
    """The rare cells: texts, booleans, numpy scalars; anything else is a TypeError."""
    if isinstance(v, str):
        ws.write_string(r, c, v)
    elif isinstance(v, bool):
        ws.write_boolean(r, c, v)
    elif hasattr(v, "item") and not hasattr(v, "__len__"):  # a numpy scalar
        write_rows(ws, [[None] * c + [v.item()]], first_row=r)
    elif isinstance(v, (int, float)):
        write_rows(ws, [[None] * c + [float(v)]], first_row=r)
    else:
        raise TypeError(f"a cell cannot hold {type(v).__name__} ({v!r})")
