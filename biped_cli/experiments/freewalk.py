"""``biped walk --robot biped12``: the free walk (beyond the thesis).

The 12-DOF robot stands, looks with its torso camera, turns in place to search when the
ball is not in view, walks to the ball on its own feet (no guide) re-localizing it at every
touchdown, and stops facing it (``locomotion.freemission``). The run folder is built under a
temporary name and appears whole, whatever the outcome; run.json is written once from the
walk's result.
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from pathlib import Path

from biped_cli.atomic import atomic_dir
from biped_cli.config import Config, dump_yaml
from biped_cli.experiments.detection import load_reference
from biped_cli.experiments.runfolder import ensure_writable, now, write_metadata
from biped_cli.locomotion.freeeyes import RANGINGS
from biped_cli.locomotion.freemission import free_walk
from biped_cli.locomotion.records import FreeWalkResult


def aids(config: Config) -> list[str]:
    """What the free walk idealises or leaves out, for run.json and the outputs."""
    return ["no guide: the robot balances itself",
            f"ranging: {RANGINGS[config.vision.ranging]}",
            "sensors: encoders, IMU, gyro and sole force/CoP sensors with seeded noise and bias "
            "(free.*_noise_*, free.*_bias_*); the CoP is the simulator's contact solution plus "
            "noise"]


def folder_name(config: Config, xy) -> str:
    """``walk-biped12-<guide>-x<X>-y<Y>-s<seed>[-push<N>]-<hash of the config as asked>``."""
    digest = hashlib.sha256(dump_yaml(config).encode()).hexdigest()[:8]
    w = config.walk
    return (f"walk-{w.robot}-{w.guide_mode}-x{xy[0]:.2f}-y{xy[1]:.2f}-s{config.run.seed}-"
            f"{digest}")


def result_info(result: FreeWalkResult) -> dict:
    """run.json's walk keys, from the result."""
    steps = sum(not s.fell for s in result.strides)
    walking = max(result.sim_s - 1e-9, 1e-9)
    return {
        "outcome": result.outcome.value, "reason": result.reason,
        "fall_reason": result.reason if result.falls else None,
        "stop_gap_m": result.stop_gap_m, "heading_error_deg": result.heading_error_deg,
        "falls": result.falls, "steps": steps,
        "fell_in_step": next((s.stride for s in result.strides if s.fell), None),
        "distance_walked_m": result.distance_walked_m, "ball_moved_m": result.ball_moved_m,
        "ball_touched": result.ball_touched,
        "speed_mps": result.distance_walked_m / walking,
        "turned_deg": result.turned_deg, "push": result.push,
        "relocalized": sum(k["found"] for k in result.looks), "looks": result.looks,
    }


def free_info(config: Config, xy, say) -> dict:
    """run.json's keys a free walk knows before it walks (and says that it starts)."""
    w = config.walk
    say(f"free walk (robot {w.robot}, no guide): looking for the ball")
    return {"robot": w.robot, "guide": w.guide_mode, "trajectory": "free walker",
            "ball_xy_m": list(xy), "phase": "none", "stop_band_m": list(w.stop_band_m),
            "stop_aim_m": config.free.stop_aim_m, "aids": aids(config),
            "ranging": config.vision.ranging}


def write_free_files(tmp: Path, config: Config, result, xy) -> None:
    """A free walk's Walk.xlsx, ticks.csv, plots and film into the folder being written."""
    from biped_cli.outputs.freewalk import write_free_outputs

    w = config.walk
    label = {"robot": w.robot, "guide": w.guide_mode,
             "ranging": RANGINGS[config.vision.ranging]}
    write_free_outputs(tmp, result, label, xy, config.vision.ball_radius_m, w.gif_fps,
                       w.stop_band_m)


NEAR_M = 0.6  # the touchdowns the approach report shows: this close to the stop pose


def rule_remaining(result: FreeWalkResult) -> list[float]:
    """The hand rule's last touchdowns: the robot's estimate at each of the distance left to
    the stop pose (m), from the first within ``NEAR_M`` on (what the approach report sets
    beside the learned approach's decisions)."""
    gaps = [s.est_gap_m for s in result.strides if math.isfinite(s.est_gap_m)]
    first = next((i for i, g in enumerate(gaps) if g <= NEAR_M), len(gaps))
    return [round(float(g), 4) for g in gaps[first:]]


def run_free_walk(config: Config, req, xy, push_ns: float | None, say) -> tuple[Path, dict]:
    """The free walk mission; (folder, run.json record)."""
    results = ensure_writable(req.results)
    started, timings = now(), {}
    folder = results / folder_name(config, xy)
    info = {**free_info(config, xy, say), "approach": "rule"}
    result = free_walk(config, xy, load_reference(config.vision), push_ns)
    timings["walk_s"], timings["simulated_s"] = result.wall_s, result.sim_s
    info.update(result_info(result), approach_remaining_m=rule_remaining(result))
    with atomic_dir(folder) as tmp:
        t0 = time.perf_counter()
        write_free_files(tmp, config, result, xy)
        timings["outputs_s"] = time.perf_counter() - t0
        write_metadata(tmp, config, req.command, {"started": started, "finished": now(),
                                                   **info, "timings_s": timings})
    return folder, json.loads((folder / "run.json").read_text(encoding="utf-8"))
