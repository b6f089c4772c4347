"""The thin ``biped walk`` command."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from biped_cli.cli.app import app
from biped_cli.cli.console import err, out
from biped_cli.cli.options import (
    ConfigFile,
    Quiet,
    Results,
    Seed,
    Store,
    finite,
    from_config,
    opt,
)
from biped_cli.config import resolve
from biped_cli.config.limits import MAX_BALL_M
from biped_cli.config.walk import WalkConfig

_W = WalkConfig()
WalkBall = Annotated[
    tuple[float, float],
    typer.Option(metavar="X Y", callback=finite, help="True ball centre on the ground, world "
                 "metres (the robot stands at the origin facing +x). The guided walk "
                 f"(thesis10) sets out for a ball {_W.min_range_m:g}-{_W.max_range_m:g} m "
                 f"ahead and at most {_W.max_lateral_m:g} m aside (walk.min_range_m, "
                 "max_range_m, max_lateral_m); biped12 turns to a ball it sees, searching "
                 f"when it is out of view. Beyond {MAX_BALL_M:g} m: refused outright."),
]


@app.command()
def walk(
    ball: WalkBall,
    seed: Seed = None,
    config: ConfigFile = None,
    results: Results = Path("results"),
    store: Store = None,
    robot: Annotated[str | None, opt(
        "thesis10 (the thesis robot on the learned tables) or biped12 (12 DOF, beyond the "
        f"thesis: balances itself, turns) {from_config('walk.robot')}.", "ROBOT")] = None,
    guide: Annotated[str | None, opt(
        "auto (the robot's own), sagittal (a labelled planarizing guide) or none "
        f"{from_config('walk.guide')}.", "GUIDE")] = None,
    push: Annotated[float | None, opt(
        "biped12: push the torso with this horizontal impulse (N s) once, at a time and "
        "direction drawn from the seed (default: no push).", "N_S", min=0.0, max=50.0)] = None,
    trajectory: Annotated[str | None, opt(
        "tables (the gait built from the learned tables) or gait (the continuous thesis gait, the "
        f"ablation) {from_config('walk.trajectory')}.", "KIND")] = None,
    kick: Annotated[bool | None, typer.Option(
        "--kick/--no-kick", help="After a reached stop, step the trailing leg through into "
        f"the ball and report how far it rolled {from_config('walk.kick')}.",
        show_default=False)] = None,
    approach: Annotated[str | None, opt(
        "biped12: learned (the scenario's approach table from the store, learned first when "
        "absent: Q-learning of each step's length and the stop on the physics robot) or rule "
        "(the hand rule) [default: learned; rule when pushed].", "HOW")] = None,
    approach_episodes: Annotated[int | None, opt(
        "biped12: learning episodes of a new approach table [default: 60].", "N", min=1,
        max=2000)] = None,
    quiet: Quiet = False,
) -> None:
    """Walk to the ball it sees, and stop in front of it.

    The default robot, biped12 (beyond the thesis), balances itself: it looks, turns toward
    the ball (searching for it if it is not in view), walks and stops facing it. --robot
    thesis10 is the thesis's walk on the sagittal guide: it reuses or learns the tables of the
    scenario and walks on the gait built from them. Both re-localize the ball at every
    touchdown (thesis 8.1 step 8). Exit codes: 0 reached, 20 fell, 21 ball lost, 22 unreachable,
    23 missed (stopped outside the band, or the ball was pushed).
    """
    from biped_cli.cli.app import _command_line
    from biped_cli.cli.console import progress_bar
    from biped_cli.experiments.approachwalk import approach_of
    from biped_cli.experiments.walk import WalkRequest, raise_for, run_walk

    cfg = resolve(config, {"run": {"seed": seed},
                           "walk": {"robot": robot, "guide": guide, "trajectory": trajectory,
                                    "kick": kick}})
    how = approach_of(cfg, approach, push)
    req = WalkRequest(tuple(ball), results, store or results / "lookup.sqlite", _command_line(),
                      push, how, approach_episodes)
    with progress_bar(approach_episodes or 60, "approach learning", quiet,
                      unit="episodes") as progress:
        outcome = run_walk(cfg, req, None if quiet else err.print, progress)
    info = outcome.info
    if not quiet and info["outcome"] in ("reached", "fell", "missed"):
        t = info["timings_s"]
        heading = ("" if "heading_error_deg" not in info else
                   f", heading error {info['heading_error_deg']:+.1f} deg")
        out.print(
            f"{info['outcome']}: {info['steps']} steps, {info['distance_walked_m']:.2f} m "
            f"walked, stop gap {info['stop_gap_m']:.3f} m{heading}, falls {info['falls']} "
            f"(guide {info['guide']}, trajectory {info['trajectory']}); walk "
            f"{t['walk_s']:.2f} s wall for {t['simulated_s']:.1f} s simulated"
            + (f", then {t['film_wait_s']:.2f} s for the film" if t.get("film_wait_s") else "")
        )
        if "kick" in info:
            out.print(kick_line(info))
        if info.get("approach") in ("learned", "reused"):
            out.print(f"approach: {info['approach']} (scenario {info['approach_scenario']}, "
                      f"{info['approach_episodes']} learning episodes) in "
                      f"{info['approach_learning_s']:.1f} s")
        out.print(f"wrote {outcome.folder}")
    raise_for(outcome)


def kick_line(info: dict) -> str:
    """What the console says about the kick."""
    k = info["kick"]
    if k is None:
        return f"kick: not tried (the walk ended {info['outcome']})"
    if k["fell"]:
        return (f"kick: FELL during its {k['fell_in_phase']} phase ({k['fall_reason']}); the "
                f"ball rolled {k['roll_m']:.2f} m")
    if not k["touched"]:
        return "kick: the foot missed the ball; the robot stayed up"
    rolling = "" if k["ball_still"] else " (still rolling when the watch ended)"
    return (f"kick: the {k['leg']} foot touched the ball, which rolled {k['roll_m']:.2f} m"
            f"{rolling}; the robot stayed up")
