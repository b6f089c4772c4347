"""`biped report`: the thesis's chapter 9 regenerated from saved run folders, beside the thesis.

Reads only complete run folders (never trains) and writes into OUT:
``figures/*.png`` and ``*.svg`` (Figs 9.13-9.30 and the forgetting study), ``summary.xlsx``
(Tables 9.7-9.13, the comparison, the forgetting tests), ``report.md`` and a self-contained
``report.html``.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from biped_cli.atomic import atomic_dir, write_text
from biped_cli.config import Config
from biped_cli.errors import BipedError, OutputError
from biped_cli.experiments.forgetting import StudyDesign
from biped_cli.experiments.runfolder import ensure_writable
from biped_cli.outputs.workbooks import TIME_UNIT
from biped_cli.report.compare import LEARNING_STRIDES, Row, compare, thesis_values
from biped_cli.report.data import ResultSet, load
from biped_cli.report.doc import Block, Heading, Para, to_html, to_markdown
from biped_cli.report.figures import FigureWriter
from biped_cli.report.forgetting import forgetting_blocks, forgetting_result
from biped_cli.report.physics import physics_blocks
from biped_cli.report.tables import (
    comparison_table,
    final_data,
    final_tables,
    t913_table,
    table_913,
    write_workbook,
)
from biped_cli.report.walk import has_walks, load_walks, walk_blocks

log = logging.getLogger(__name__)

REPORT_MD, REPORT_HTML, SUMMARY_XLSX = "report.md", "report.html", "summary.xlsx"


class NoRunsError(BipedError):
    """The results folder holds no complete run of the report's configuration."""


@dataclass(frozen=True)
class ReportOutcome:
    """Where the report went and what it found."""

    out: Path
    runs: int
    seeds: int
    holds: int
    compared: int
    figures: int
    walks: int = 0  # walk folders, when the report is chapter 8 only
    damaged: tuple[tuple[Path, str], ...] = ()  # run folders skipped, and what is wrong


def _thesis_913() -> dict[str, list[int]]:
    out: dict[str, list[int]] = {}
    for v in thesis_values():
        if v["source"] == "Table 9.13":
            out.setdefault(v["joint"], []).append(v["value"])
    return out


def _intro(rs: ResultSet, rows: list[Row]) -> list[Block]:
    compared = [r for r in rows if r.holds is not None]
    holds = sum(r.holds for r in compared)
    seeds = rs.seeds()
    return [
        Heading("The thesis's chapter 9, reproduced", 1),
        Para(
            f"Backend `{rs.config.run.backend}`; {len(seeds)} seed(s) of the thesis grid "
            f"({', '.join(map(str, seeds[:10]))}{' ...' if len(seeds) > 10 else ''}); "
            f"{len(rs.runs)} complete run folders read. Every number below is computed from "
            "the saved run records; nothing was trained for this report."
            + _damaged_note(rs.damaged)
        ),
        Para(
            f"Of the {len(rows)} numbers the thesis publishes in chapter 9 (digest §6), "
            f"{len(compared)} could be compared with our runs, and {holds} of those hold: the "
            "thesis's value lies inside the range 95 % of our seeds fall in (for a range the "
            "thesis gives: the two ranges overlap). The thesis shows one run per setting, so "
            "this asks whether one of our runs could have printed its number."
        ),
    ]


def _damaged_note(damaged: list[tuple[Path, str]]) -> str:
    if not damaged:
        return ""
    names = ", ".join(f"`{folder.name}`" for folder, _ in damaged[:5])
    more = " ..." if len(damaged) > 5 else ""
    return (f" {len(damaged)} damaged run folder(s) were skipped ({names}{more}): a file "
            "missing, a symlink, oversized, or not what a run writes.")


def _comparison(rows: list[Row]) -> list[Block]:
    return [
        Heading("Ours beside the thesis"),
        Para(
            "Ours: median over seeds; the 95 % bootstrap interval of that median; the central "
            "95 % of the seeds. Times are the wall clock of our Python loop and are not "
            "comparable with the thesis's MATLAB times; they are listed because the thesis "
            "lists them."
        ),
        comparison_table(rows),
    ]


def _walks_only(results: Path, out: Path | None) -> ReportOutcome:
    """The report of a results folder that holds walks and no chapter-9 runs."""
    out = Path(out) if out is not None else results / "report"
    ensure_writable(out.parent)
    with atomic_dir(out) as tmp:  # a report lands whole or not at all
        damaged: list = []
        walks = walk_blocks(results, tmp, damaged)
        blocks = [
            Heading("biped: the walks of chapter 8", 1),
            Para(f"{results} holds walks and no chapter-9 runs, so this report is the walk "
                 "section only (`biped reproduce --study thesis` adds chapter 9)."
                 + _damaged_note(damaged)),
            *walks,
        ]
        write_text(tmp / REPORT_MD, to_markdown(blocks))
        write_text(tmp / REPORT_HTML, to_html(blocks, "biped: the walks of chapter 8", tmp))
    return ReportOutcome(out, 0, 0, 0, 0, 1, walks=len(load_walks(results)),
                         damaged=tuple(damaged))


def _figure_specs(joints: list[str]) -> list[tuple[str, tuple, dict]]:
    """Figs 9.13-9.30 in reading order: (``FigureWriter`` method, args, keyword args)."""
    phases = ("learning", "execution")
    specs = [("iterations", (j,), {}) for j in joints]
    specs += [("total_time", (j, p), {}) for j in joints for p in phases]
    specs.append(("random_values", (), {}))
    specs += [("reward", (j, p), {}) for j in joints for p in phases]
    specs.append(("combined", ("iterations", "9.29", "Iterations"), {}))
    specs.append(
        ("combined", ("total_time_s", "9.30", f"Total time ({TIME_UNIT})"), {"time": True})
    )
    return specs


def build_report(
    results: Path,
    out: Path | None,
    config: Config,
    design: StudyDesign | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> ReportOutcome:
    """Read the run folders under ``results`` and write the report into ``out``.

    ``progress(done, total)`` after each step: reading the runs, each figure, the tables, pages.
    """
    results = Path(results)
    specs = _figure_specs(list(config.joints))
    # ticks: before and after reading, each figure, five tables and studies, the two pages
    steps = iter(range(len(specs) + 9))
    tick = (lambda: progress(next(steps), len(specs) + 8)) if progress else (lambda: None)
    if results.exists() and not results.is_dir():
        raise NoRunsError(f"results folder {results} is a file, not a folder; pass the "
                          "--results folder your runs went to")
    if not results.is_dir():
        raise NoRunsError(
            f"results folder {results} does not exist; run `biped reproduce --results {results}` "
            "first, or pass the --results folder your runs went to"
        )
    tick()
    rs = load(results, config, design)
    if not rs.seeds() and not any(
        rs.select(rs.design.joint, "learning", rs.design.episodes, v, s)
        for v in rs.design.variants
        for s in rs.design.scenarios
    ):
        if has_walks(results):  # `biped reproduce --study walk` alone: chapter 8 only
            return _walks_only(results, out)
        raise NoRunsError(
            f"no complete runs of this configuration (backend {config.run.backend}) under "
            f"{results}; run `biped reproduce --results {results}` first"
        )
    out = Path(out) if out is not None else results / "report"
    if out.is_file() or out.is_symlink():
        raise OutputError(f"report folder {out} is a file or a symlink; pass --out DIR")
    ensure_writable(out.parent)
    with atomic_dir(out) as tmp:  # a report lands whole or not at all
        n_figs, rows = _write(rs, results, tmp, specs, tick)
    compared = [r for r in rows if r.holds is not None]
    log.info("report: %d figures, %d/%d values hold", n_figs, sum(r.holds for r in compared),
             len(compared))
    return ReportOutcome(out, len(rs.runs), len(rs.seeds()), sum(r.holds for r in compared),
                         len(compared), n_figs, damaged=tuple(rs.damaged))


# size: the report's sections in reading order, one call each, a progress tick between them
def _write(
    rs: ResultSet, results: Path, out: Path, specs: list, tick: Callable
) -> tuple[int, list[Row]]:
    """Write the figures, workbook and pages into ``out``; the number of figures, the rows."""
    # Files read lazily are read first, so a damaged run is dropped before any figure uses it.
    for joint in rs.config.joints:
        for run in rs.select(joint, "learning", LEARNING_STRIDES):
            rs.q_of(run)
    physics = physics_blocks(rs)
    walks = walk_blocks(results, out, rs.damaged)
    figs = FigureWriter(rs, out)
    tick()
    fig_blocks = []
    for name, args, kwargs in specs:
        fig_blocks.append(getattr(figs, name)(*args, **kwargs))
        tick()
    fig_blocks = [f for f in fig_blocks if f is not None]

    rows = compare(rs)
    tick()
    finals = final_data(rs)
    t913 = table_913(rs)
    thesis_913 = _thesis_913()
    tick()
    study = forgetting_result(rs)
    tick()
    fig_forget = figs.forgetting(rs.design)
    tick()
    write_workbook(out / SUMMARY_XLSX, finals, t913, rows, study.tests, thesis_913)
    tick()

    blocks: list[Block] = _intro(rs, rows) + _comparison(rows)
    blocks += [
        Heading("Tables 9.7-9.13"),
        Para(f"Also in `{SUMMARY_XLSX}`, in the thesis's layouts (one sheet per table)."),
    ]
    if t913:
        blocks.append(t913_table(t913, thesis_913))
    blocks += final_tables(finals)
    blocks += physics + walks
    blocks += [Heading("Figures 9.13-9.30")] + fig_blocks
    blocks += forgetting_blocks(rs, study, fig_forget)

    write_text(out / REPORT_MD, to_markdown(blocks))
    tick()
    write_text(out / REPORT_HTML, to_html(blocks, "biped: the thesis reproduced", out))
    tick()
    return len(fig_blocks) + (fig_forget is not None), rows
