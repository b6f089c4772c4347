"""Chapter 8 of the report: the walks to the ball, from saved ``biped walk`` run folders.

The thesis claims (8.1 step 8, 10.1) that the biped walks to the ball using the learned
trajectories, stops at it, and observes the ball at regular intervals (10.1). Each claim gets a
verdict from the measured walks, and the ablation sets the gait built from the tables
beside the continuous thesis gait they quantise.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure as MplFigure

from biped_cli.experiments.runfolder import RUN_JSON, load_run
from biped_cli.learning.records import DamagedRunError
from biped_cli.outputs.plots import save_figure
from biped_cli.report import walk_record
from biped_cli.report.approach import approach_blocks
from biped_cli.report.doc import Block, Figure, Heading, Para, Table
from biped_cli.report.fmt import fixed, sci

WALK_FIG = "fig_ch8_walk_gaps.png"


def load_walks(results: Path, damaged: list | None = None) -> list[dict]:
    """The run.json of every complete walk folder under ``results``; damaged ones are skipped
    (appended to ``damaged`` as (folder, why)). Bounded reads; symlinks are not followed."""
    walks = []
    for root, dirs, files in os.walk(results):
        dirs[:] = sorted(d for d in dirs if not d.startswith("."))
        folder = Path(root)
        # a walk folder holds no runs; a stray run.json elsewhere hides nothing below it
        if RUN_JSON not in files or not folder.name.startswith("walk-"):
            continue
        dirs[:] = []
        try:
            info = _legacy(load_run(folder))
        except DamagedRunError as exc:
            why = str(exc)
        else:
            why = walk_record.problem(info)
            if why is None:
                walks.append({**info, "_folder": folder})
                continue
            why = f"{folder / RUN_JSON}: {why}"
        if damaged is not None:
            damaged.append((folder, why))
    return walks


def _legacy(info: dict) -> dict:
    """A walk folder written before run.json said ``steps`` (it said ``strides``)."""
    if "steps" not in info and "strides" in info:
        return {**info, "steps": info["strides"], "fell_in_step": info.get("fell_in_stride")}
    return info


def has_walks(results: Path) -> bool:
    """True when ``results`` holds a walk the chapter-8 section reports (any walk: guided,
    unguided or free)."""
    return bool(load_walks(results))


def _free(walk: dict) -> bool:
    return walk.get("robot") == "biped12"


def _free_table(walks: list[dict], band) -> Table:
    """The free walks (biped12, no guide): what the guided thesis walk cannot show."""
    walked = [r for r in walks if r.get("steps")]
    ok = [r for r in walked if r["outcome"] == "reached"]
    gaps = np.array([r["stop_gap_m"] for r in ok])
    heading = [abs(r["heading_error_deg"]) for r in ok]
    pushed = [r for r in walks if r.get("push")]
    row = (str(len(walks)), str(len(ok)), str(sum(r.get("falls", 0) for r in walks)),
           f"{int(np.sum((gaps >= band[0]) & (gaps <= band[1])))}/{len(walked)}",
           f"{fixed(gaps.mean(), 3)} ± {fixed(gaps.std(), 3)}" if gaps.size else "–",
           fixed(float(np.median(heading)), 1) if heading else "–",
           fixed(float(np.mean([r["speed_mps"] for r in walked])), 3) if walked else "–",
           f"{sum(r['outcome'] == 'reached' for r in pushed)}/{len(pushed)}")
    return Table(("walks", "reached", "falls", "gap in band", "gap (m)",
                  "median |heading error| (deg)", "mean speed (m/s)", "pushed: reached"),
                 (row,), "The free walk (robot biped12: 12 DOF with ankle roll, beyond the "
                 "thesis; no guide, it balances itself and turns; noisy sensors; ranging: "
                 f"{', '.join(sorted({str(r.get('ranging')) for r in walks}))}; "
                 "depth is the renderer's depth buffer, an idealised sensor).")


def _clean(runs: list[dict], band) -> list[dict]:
    """The walks that stopped standing in the band before an untouched ball (as README)."""
    return [r for r in runs if r.get("steps") and r["outcome"] in ("reached", "missed")
            and band[0] <= r["stop_gap_m"] <= band[1] and not r.get("ball_touched")
            and r.get("ball_moved_m", 0.0) <= walk_record.MOVED_M]


def _row(kind: str, runs: list[dict], band) -> tuple[str, ...]:
    walked = [r for r in runs if r.get("steps")]
    # the gap's figures are of the clean stops only: a pushed ball's gap is not a stop's
    gaps = np.array([r["stop_gap_m"] for r in _clean(runs, band)])
    mean = lambda key: float(np.mean([r[key] for r in walked])) if walked else None  # noqa: E731
    spread = (f"{fixed(gaps.mean(), 3)} ± {fixed(gaps.std(), 3)} "
              f"({fixed(gaps.min(), 3)}–{fixed(gaps.max(), 3)})" if gaps.size else "–")
    return (
        kind, str(len(runs)), str(sum(r["outcome"] == "reached" for r in runs)),
        str(sum(r.get("falls", 0) for r in runs)), f"{gaps.size}/{len(walked)}",
        # one precision per quantity: mm for lengths, speeds; 0.01 deg; 3 digits for the jerk
        spread, fixed(mean("distance_walked_m"), 3), fixed(mean("speed_mps"), 3),
        fixed(mean("tracking_rms_deg"), 2), sci(mean("reference_jerk_deg_s3")),
    )


def _figure(walks: list[dict], out: Path, band) -> Figure:
    fig = MplFigure(figsize=(7.5, 4.0), layout="constrained")
    ax = fig.add_subplot()
    for kind, marker in (("tables", "o"), ("gait", "x")):
        runs = [r for r in walks if r["trajectory"] == kind and r.get("steps")]
        ax.plot([r["ball_xy_m"][0] for r in runs], [r["stop_gap_m"] for r in runs], marker,
                label=f"{kind} ({len(runs)} walks)")
    ax.axhspan(*band, color="green", alpha=0.12, label="stop band")
    ax.set_xlabel("ball centre ahead of the robot (m)")
    ax.set_ylabel("gap, leading toe to ball surface (m)")
    ax.legend()
    save_figure(fig, out / WALK_FIG)
    return Figure(WALK_FIG, "Stop gap against the ball's distance, the gait from the tables "
                  "and the continuous gait (sagittal guide; the band is walk.stop_band_m).")


def _quantised(tables: list[dict]) -> str:
    """What the tables' gait is, from the walks' own record of their chains."""
    stories = [r["tables"] for r in tables if isinstance(r.get("tables"), dict)
               and isinstance(r["tables"].get("hand_quantised"), int)]
    seeds = sorted({r.get("seed") for r in tables})
    if not stories:
        return "on the tables' gait (whether their chains are a hand quantisation was not " \
               "recorded)"
    every = sum(s["hand_quantised"] == s.get("count") for s in stories)
    count = max(s.get("count", 0) for s in stories)
    return (f"on a quantised gait: in {every} of {len(stories)} walks "
            f"(seed{'s' if len(seeds) > 1 else ''} {', '.join(map(str, seeds))}) every one "
            f"of the {count} tables' chains visits each grid state of its segment in order, "
            "the same as quantising the gait by hand")


def _ranged(walks: list[dict]) -> str:
    """How the looks ranged the ball, from the walks' records."""
    kinds = sorted({str(r.get("ranging", "not recorded")) for r in walks})
    names = {"camera": "the camera model (size and ground ray)",
             "depth": "the renderer's depth buffer, an idealised range sensor"}
    return "ball ranged by " + " and ".join(names.get(k, k) for k in kinds)


GUIDED = "the sagittal guide does all lateral balancing (it holds roll, yaw and sideways motion)"


def _verdicts(tables: list[dict], band) -> Table:
    walked = [r for r in tables if r.get("steps")]
    ok = [r for r in walked if r["outcome"] == "reached" and not r.get("falls")]
    stops = _clean(ok, band)
    looks = [k for r in walked for k in r.get("looks", [])]
    found = sum(k["found"] for k in looks)
    steps = sum(r["steps"] for r in walked)

    def verdict(good: int, of: int, *why: str) -> str:
        word = "holds" if of and good == of else ("partly" if good else "does not hold")
        return "; ".join((word, *why))

    return Table(
        ("thesis claim", "measured", "verdict"),
        (("“walks according to the trained trajectory from the previous step, and then walks "
          "near to the identified object” (10.1)",
          f"{len(ok)} of {len(walked)} walks on the tables' gait reached it, no fall",
          verdict(len(ok), len(walked), _quantised(walked), GUIDED)),
         ("“as soon as bipedal reaches the ball it stops” (10.1)",
          f"{len(stops)} of {len(walked)} stopped {band[0]}-{band[1]} m short, ball untouched",
          verdict(len(stops), len(walked), GUIDED,
                  "the stop's aim is calibrated per trajectory on a shifted grid")),
         ("“observed at regular interval of time to avoid a collision” (10.1): the ball "
          "re-localized at every touchdown",
          f"{len(looks)} looks in {steps} steps (one per touchdown), {found} found",
          verdict(found, len(looks), _ranged(walked))
          if looks else "not measured")),
        "Verdicts from the walks on the tables' gait (robot thesis10, sagittal guide); "
        "each verdict says on what it holds.",
    )


def _unguided_table(runs: list[dict]) -> Table:
    """The thesis robot's walks without the guide: reported, not dropped (they fall)."""
    rows = tuple(
        (f"{r['ball_xy_m'][0]:.2f}, {r['ball_xy_m'][1]:+.2f}", r["trajectory"], str(r["seed"]),
         r["outcome"], str(r.get("steps", 0)), r.get("fall_reason") or "–")
        for r in sorted(runs, key=lambda r: (tuple(r["ball_xy_m"]), r["trajectory"], r["seed"])))
    return Table(("ball x, y (m)", "trajectory", "seed", "outcome", "steps landed",
                  "fall"), rows,
                 f"The thesis robot without the guide (walk.guide none): {len(runs)} walks, "
                 f"{sum(r.get('falls', 0) for r in runs)} fell. Its legs have no ankle roll, "
                 "so nothing holds it up sideways; no verdict above counts these walks.")


def _links(walks: list[dict], out: Path) -> Table:
    """Every walk's folder and film, relative to the report."""
    rows = []
    for r in sorted(walks, key=lambda r: str(r["_folder"])):
        rel = Path(os.path.relpath(r["_folder"], out)).as_posix()
        film = r["_folder"] / "walk.gif"
        rows.append((f"[{r['_folder'].name}]({rel}/)", r["outcome"],
                     f"[walk.gif]({rel}/walk.gif)" if film.is_file() else "–"))
    return Table(("walk folder", "outcome", "film"), tuple(rows),
                 "The walks' folders (Walk.xlsx, ticks.csv, plots, run.json) and films.")


def walk_blocks(results: Path, out: Path, damaged: list | None = None) -> list[Block]:
    """The chapter-8 section, or nothing when there are no walks under ``results`` (damaged
    walk folders are appended to ``damaged``)."""
    loaded = load_walks(results, damaged)
    walks = [w for w in loaded if w.get("guide") == "sagittal"]
    # the learned approach's walks have a section of their own (report.approach)
    free = [w for w in loaded if _free(w) and w.get("approach") not in ("learned", "reused")]
    unguided = [w for w in loaded if not _free(w) and w.get("guide") == "none"]
    if not loaded:
        return []
    band = tuple((walks or free or loaded)[0].get("stop_band_m", (0.05, 0.30)))
    blocks: list[Block] = [Heading("Chapter 8: the walk to the ball")]
    if walks:
        blocks += _guided_blocks(walks, out, band)
    if unguided:
        blocks.append(_unguided_table(unguided))
    if free:
        blocks.append(_free_table(free, band))
    blocks += approach_blocks(loaded, out)
    return blocks + [_links(loaded, out)]


def _guided_blocks(walks: list[dict], out: Path, band) -> list[Block]:
    tables = [w for w in walks if w["trajectory"] == "tables"]
    header = ("trajectory", "walks", "reached", "falls", "gap in band, ball untouched",
              "gap mean ± sd (min–max) of those (m)", "distance (m)", "speed (m/s)",
              "tracking RMS (deg)", "reference jerk (deg/s³)")
    rows = tuple(_row(k, [w for w in walks if w["trajectory"] == k], band)
                 for k in ("tables", "gait") if any(w["trajectory"] == k for w in walks))
    return [
        Para("Measured walks of `biped walk` on the sagittal guide (a labelled aid: it holds "
             "roll, yaw and sideways motion). `tables`: the gait built from the learned lookup "
             "tables; `gait`: the continuous thesis gait they quantise (the ablation). "
             f"{len(walks)} walks: {len({tuple(w['ball_xy_m']) for w in walks})} ball "
             f"positions, {len({w.get('seed') for w in walks})} seed(s)."),
        _verdicts(tables, band),
        Table(header, rows, "Tables against the continuous gait: the tables' gait is the "
              "gait quantised to the thesis grids, so what they add is measured here."),
        _figure(walks, out, band),
    ]
