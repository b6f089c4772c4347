"""``biped walk``: see the ball, decide on the tables, walk to it, stop (thesis 8.1, 9.3).

1. See: render the torso camera's view, detect and localize the ball (``scenario.sight``);
   its rounded position is the scenario key of the lookup store (9.3.1).
2. Decide: reuse the stored segment tables of that scenario (execution phase), or learn
   the missing ones first (learning phase) (9.4.3; ``locomotion.trajectory``).
3. Walk with the gait built from the tables (or, ``--trajectory gait``, the continuous
   thesis gait: the ablation), aiming at the ball where it was seen.
4. Stop, and score the stop against the simulation's truth.

The run folder is built under a temporary name and appears whole. Outcomes other than
``reached`` also leave a complete folder, then raise their error (distinct exit codes).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import time
from dataclasses import dataclass
from pathlib import Path

from biped_cli.atomic import atomic_dir
from biped_cli.config import Config, dump_yaml
from biped_cli.config.limits import MAX_BALL_M, check_walk_size
from biped_cli.errors import ConfigError, NotFoundError, UnreachableError, WalkFellError
from biped_cli.experiments.runfolder import ensure_writable, now, write_metadata
from biped_cli.experiments.scenario import sight, with_scenario
from biped_cli.learning.store import LookupStore
from biped_cli.locomotion import metrics
from biped_cli.locomotion.curves import Reference, gait_reference
from biped_cli.locomotion.gait import THESIS_GAIT, scaled
from biped_cli.locomotion.protocol import Outcome
from biped_cli.locomotion.trajectory import obtain_tables, table_curves
from biped_cli.locomotion.walking import walk
from biped_cli.outputs.walk import TICK_CONVENTIONS, write_walk_outputs
from biped_cli.sim.scene import ball_in_view


@dataclass(frozen=True)
class WalkRequest:
    """What ``biped walk`` was asked: the ball's true position and where to write."""

    ball_xy: tuple[float, float]
    results: Path
    store: Path
    command: str = "biped walk"
    push_ns: float | None = None  # free walk: a push of this impulse (N s), drawn from the seed
    approach: str = "rule"  # free walk: "learned" (the store's approach table) or "rule"
    approach_episodes: int | None = None  # learning episodes of a new approach table


@dataclass(frozen=True)
class WalkOutcome:
    """A finished walk mission: its folder and run.json record."""

    folder: Path
    info: dict


def check_ball(config: Config, xy) -> tuple[float, float]:
    """The ball position as floats, checked with the walk's size before any work starts:
    ConfigError for non-numbers, a ball inside the robot or tables too big to learn,
    UnreachableError for a ball farther than any walk (its folder is never made)."""
    x, y = (float(v) for v in xy)
    if not (math.isfinite(x) and math.isfinite(y)):
        raise ConfigError(f"--ball must be two finite numbers (m), got {x} {y}")
    if math.hypot(x, y) > MAX_BALL_M:
        raise UnreachableError(f"the ball is {math.hypot(x, y):.3g} m away, beyond any walk "
                               f"(at most {MAX_BALL_M:g} m; walk.max_range_m = "
                               f"{config.walk.max_range_m} m)")
    check_walk_size(config)
    inside = config.vision.ball_radius_m + 0.15  # the sole reaches 0.15 m ahead of the ankle
    if abs(x) < inside and abs(y) < inside:
        raise ConfigError(f"ball at x={x:.2f} y={y:.2f} m overlaps the robot; put it ahead, "
                          "e.g. --ball 1.5 0")
    return x, y


def _side(x: float) -> str:
    """Where a ball at ``x`` <= 0 m is: level with the robot's ankles is beside it."""
    return "beside" if x == 0 else "behind"


def _unreachable(config: Config, xy, what: str = "ball", ranges: bool = True) -> str | None:
    """Why the guided walk cannot set out for a ball at ``xy`` (world m), or None: outside
    the envelope it works in (walk.min_range_m .. max_range_m ahead, max_lateral_m aside).
    The ball asked for is held to all of it; the ball as seen (``ranges`` False) only to
    its side, so a sighting's few cm of error at the envelope's edge refuse nothing."""
    w, (x, y) = config.walk, xy
    if x <= 0:
        return f"the {what} is {_side(x)} the robot (x={x:.2f} m)"
    if not ranges:
        return None
    if x > w.max_range_m:
        return (f"the {what} is too far: {x:.2f} m ahead is beyond walk.max_range_m = "
                f"{w.max_range_m:g} m")
    if x < w.min_range_m:
        return (f"the {what} is too near: {x:.2f} m is nearer than walk.min_range_m = "
                f"{w.min_range_m:g} m")
    if abs(y) > w.max_lateral_m:
        return (f"the {what} is too far aside: {y:+.2f} m is beyond walk.max_lateral_m = "
                f"{w.max_lateral_m:g} m")
    return None


def aids(config: Config) -> list[str]:
    """What the guided walk idealises, for run.json (docs/walk.md "What is idealised")."""
    guide = ("the sagittal guide holds roll, yaw and sideways motion: it does all lateral "
             "balancing" if config.walk.guide_mode == "sagittal" else "no guide")
    ranging = {"camera": "ranging: the camera model (apparent size and ground ray)",
               "depth": "ranging: the renderer's depth buffer, an idealised range sensor"}
    return [guide, ranging.get(config.vision.ranging, f"ranging: {config.vision.ranging}"),
            "IMU: the simulation's true torso pitch and pitch rate, no noise or bias",
            "encoders: the simulation's exact joint angles",
            "foot force sensors: the simulation's contact forces and contact positions (the "
            "ZMP is their centre of pressure)"]


def folder_name(config: Config, xy) -> str:
    """``walk-<trajectory>-<guide>-x<X>-y<Y>-s<seed>-<hash of the config as asked>``."""
    digest = hashlib.sha256(dump_yaml(config).encode()).hexdigest()[:8]
    w = config.walk
    return (f"walk-{w.trajectory}-{w.guide_mode}-x{xy[0]:.2f}-y{xy[1]:.2f}-s{config.run.seed}"
            f"-{digest}")


def reference(config: Config, store: Path) -> tuple[Reference, float, dict]:
    """The reference to walk, the odometry slip that goes with it, and the tables' story."""
    pattern = scaled(THESIS_GAIT, config.walk.period_s)
    if config.walk.trajectory == "gait":
        return gait_reference(pattern), config.walk.odo_slip_m.gait, {"phase": "none"}
    tables = obtain_tables(config, pattern, store)
    ref = Reference(pattern.period_s, table_curves(config, pattern, tables))
    story = {"phase": tables.phase, "learned": tables.learned, "reused": tables.reused,
             "seconds": tables.seconds, "count": len(tables.tables),
             "hand_quantised": tables.hand_quantised}
    return ref, config.walk.odo_slip_m.tables, story


def see(config: Config, req: WalkRequest, timings: dict) -> tuple[Config, dict]:
    """Step 1: the sighting (config keyed by its scenario) or the outcome that ends here."""
    t0 = time.perf_counter()
    # the ball asked for, against the envelope first: its real cause, before the camera's
    why = _unreachable(config, req.ball_xy)
    if why is None and not ball_in_view(config.vision, req.ball_xy):
        why = "the ball is outside the camera's view"
    if why is not None:
        return config, {"outcome": "unreachable", "reason": why}
    try:
        seen = sight(config, req.results, req.ball_xy)
    except NotFoundError:
        timings["see_s"] = time.perf_counter() - t0
        return config, {"outcome": "ball_lost", "reason": "no ball found in the camera view"}
    timings["see_s"] = time.perf_counter() - t0
    xyz = (seen.summary["localization"] or {}).get("world_xyz_m")
    if xyz is None:
        return config, {"outcome": "ball_lost", "reason": "the ball could not be localized"}
    info = {"scenario": seen.scenario, "seen_ball_xy_m": [xyz[0], xyz[1]],
            "detection_folder": str(seen.folder)}
    why = _unreachable(config, xyz[:2], "ball as seen", ranges=False)
    if why is not None:
        info.update(outcome="unreachable", reason=why)
    return with_scenario(config, seen.scenario), info


def run_walk(config: Config, req: WalkRequest, say=None, progress=None) -> WalkOutcome:
    """The whole mission; the folder is complete whatever the outcome (see ``raise_for``)."""
    say = say or (lambda line: None)
    xy = check_ball(config, req.ball_xy)
    req = dataclasses.replace(req, ball_xy=xy)
    if config.walk.robot == "biped12" and req.approach == "learned":  # issue 17
        from biped_cli.experiments.approachwalk import run_approach_walk

        return WalkOutcome(*run_approach_walk(config, req, xy, say, progress))
    if config.walk.robot == "biped12":  # the hand rule's free walk uses no lookup store
        from biped_cli.experiments.freewalk import run_free_walk

        return WalkOutcome(*run_free_walk(config, req, xy, req.push_ns, say))
    if req.push_ns:
        raise ConfigError("--push is for the free walk: add --robot biped12")
    if config.walk.trajectory == "tables":
        LookupStore(req.store).check()  # a bad store is refused before the sighting's folder
    results = ensure_writable(req.results)
    started, timings = now(), {}
    # named by what was asked (the scenario comes from the sighting), so a plan knows it
    folder = results / folder_name(config, xy)
    config, info = see(config, req, timings)
    w = config.walk
    info.update(robot=w.robot, push=None, guide=w.guide_mode, trajectory=w.trajectory,
                ball_xy_m=list(xy), phase="none", ranging=config.vision.ranging,
                aids=aids(config),
                stop_band_m=list(w.stop_band_m))
    if w.kick:  # asked for; tried only after a reached stop (then replaced by its record)
        info.update(kick=None, kick_roll_m=None, kick_fell=None)
    result = None
    if "outcome" not in info:
        say(f"ball seen at x={info['seen_ball_xy_m'][0]:.2f} y={info['seen_ball_xy_m'][1]:.2f}"
            f" m -> scenario {info['scenario']}")
        ref, slip, story = reference(config, req.store)
        timings["tables_s"] = story.get("seconds", 0.0)
        info["phase"] = story["phase"] if w.trajectory == "tables" else "none"
        info["tables"] = story
        if w.trajectory == "tables":
            verb = "reused" if story["phase"] == "execution" else "learned"
            n = story["reused"] if verb == "reused" else story["learned"]
            say(f"tables: {verb} {n} segment tables ({story['phase']} phase) in "
                f"{story['seconds']:.2f} s")
        from biped_cli.experiments.detection import load_reference  # OpenCV, when it looks

        result = walk(config, ref, xy, info["seen_ball_xy_m"][0], slip,
                      reference_bgr=load_reference(config.vision))
        timings["walk_s"], timings["simulated_s"] = result.wall_s, result.sim_s
        info.update(result_info(result), **metrics.summary(result, ref),
                    ticks_csv=TICK_CONVENTIONS)
    with atomic_dir(folder) as tmp:
        t0 = time.perf_counter()
        label = {"guide": w.guide_mode, "trajectory": w.trajectory, "phase": info["phase"]}
        if result is not None:
            write_walk_outputs(tmp, result, label, xy, config.vision.ball_radius_m,
                               result.foot_m, w.tick_decimation, w.gif_fps, w.stop_band_m)
        timings.update(_output_timings(result, t0))
        write_metadata(tmp, config, req.command, {
            "started": started, "finished": now(), **info,
            "timings_s": timings,
        })
    return WalkOutcome(folder, json.loads((folder / "run.json").read_text(encoding="utf-8")))


def _output_timings(result, t0: float) -> dict:
    """The outputs' wall time since ``t0``, apart from how long writing walk.gif waited for
    the film's process to finish drawing (``film_wait_s``; the other files were written
    meanwhile)."""
    wait = getattr(result.film, "wait_s", 0.0) if result is not None else 0.0
    return {"film_wait_s": wait, "outputs_s": time.perf_counter() - t0 - wait}


def result_info(result) -> dict:
    """run.json's walk keys, from the result (written once, with the mission's keys)."""
    return {
        "outcome": result.outcome.value, "fall_reason": result.fall_reason,
        "stop_gap_m": result.stop_gap_m, "falls": result.falls,
        # steps that landed: a walk that fell counts the steps before the fall
        "steps": sum(not s.fell for s in result.strides),
        "fell_in_step": next((s.stride for s in result.strides if s.fell), None),
        "distance_walked_m": result.distance_walked_m,
        "ball_moved_m": result.ball_moved_m, "ball_touched": result.ball_touched,
        "end_speed_mps": result.end_speed_mps,
        "relocalized": sum(k["found"] for k in result.looks),
        "looks": result.looks,
        **_kick_info(result),
    }


def _kick_info(result) -> dict:
    """run.json's kick keys: absent when no kick was asked; None when it was not tried."""
    if result.kick is None:
        return {}
    k = result.kick
    return {"kick": k, "kick_roll_m": k["roll_m"], "kick_fell": k["fell"],
            "falls": result.falls + int(k["fell"])}


def raise_for(outcome: WalkOutcome) -> None:
    """The error of an outcome other than reached: ``Outcome.error`` gives its exit code."""
    info = outcome.info
    where = f"; see {outcome.folder}"
    kind = Outcome(info["outcome"])
    if kind is Outcome.REACHED and info.get("kick_fell"):
        raise WalkFellError(f"the robot reached the ball, then fell during the kick "
                            f"({info['kick']['fall_reason']}){where}")
    if kind.error is not None:
        raise kind.error(f"{_why(kind, info)}{where}")


def _why(kind: Outcome, info: dict) -> str:
    """The one-line message of an outcome other than reached."""
    if kind is Outcome.FELL:
        return f"the robot fell ({info['fall_reason']}) after {info['steps']} steps"
    if kind is Outcome.MISSED and info.get("reason"):
        return f"the robot missed the ball: {info['reason']}"
    if kind is Outcome.BALL_LOST:
        return info.get("reason") or (
            f"the ball was lost from the camera's view after {info['steps']} steps; the "
            "robot stopped")
    if kind is Outcome.UNREACHABLE:
        return info["reason"]
    lo, hi = info["stop_band_m"]
    why = (f"the ball was pushed {info['ball_moved_m']:.2f} m before the stop"
           if info["ball_moved_m"] > 0.01 else
           f"it stopped {info['stop_gap_m']:.2f} m from the ball, outside {lo}-{hi} m")
    return f"the robot stopped standing but missed the ball: {why}"
