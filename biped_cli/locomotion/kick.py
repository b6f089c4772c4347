"""The kick after a reached stop (thesis 8.1: "kick if possible"): step the trailing leg
through into the ball, bring it back, stand.

The robot has stopped on both feet, the leading foot nearest the ball. A scripted swing of a
leg from that stance stays short of the ball (the legs are 0.76 m long and both feet carry
weight), so the kick moves in five quasi-static keyframed phases, each a smoothstep blend of
the pelvis and the kicking ankle, both placed relative to the leading (stance) ankle and
turned into joint targets by planar leg IK (soles flat, torso upright):

1. shift: the pelvis moves forward over the leading ankle and down a little, so the leading
   foot carries the weight;
2. lift: the trailing foot rises off the ground where it stood;
3. swing: it swings forward past the stance foot, low, to a point ``walk.kick_through_m``
   past where the robot sees the ball's near surface (odometry and the last look), or as
   far as the leg reaches;
4. back: it comes back and is put down beside the stance foot (a long swing back to its old
   footprint pitched the robot over);
5. stand: the robot straightens up on both feet, side by side.

The balance terms of the walk (torso-pitch P, the ZMP compensator through the loaded
ankles) act throughout. The fall test runs every step; a fall during the kick is reported.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from biped_cli.locomotion import kinematics as kin
from biped_cli.locomotion.sensing import OTHER
from biped_cli.sim.walkworld import LegGeometry

PHASES = ("shift", "lift", "swing", "back", "lower", "stand")


@dataclass(frozen=True)
class KickPlan:
    """Where things are at the kick's start, relative to the leading (stance) ankle (m)."""

    leading: str
    dx_m: float  # trailing ankle this far behind the leading one
    hit_x_m: float  # kicking ankle's farthest x
    pelvis_x_m: float  # pelvis over the leading sole during the kick
    pelvis_z_m: float  # pelvis height above the ankles during the kick
    stand_z_m: float  # pelvis height standing split
    end_z_m: float  # pelvis height standing at the end, feet side by side


def leg_ik(geo: LegGeometry, dx_m: float, dz_m: float) -> kin.Leg:
    """URDF (hip, knee, ankle) putting the ankle ``dx_m`` ahead of and ``dz_m`` below the hip,
    sole flat, torso upright; beyond reach, the straight leg pointing at the target."""
    t_len, s_len = geo.thigh_m, geo.shank_m
    d = min(math.hypot(dx_m, dz_m), t_len + s_len - 1e-6)
    cos_k = (d * d - t_len * t_len - s_len * s_len) / (2 * t_len * s_len)
    knee = math.acos(max(-1.0, min(1.0, cos_k)))
    alpha = math.atan2(dx_m, dz_m)
    thigh = alpha + math.atan2(s_len * math.sin(knee), t_len + s_len * math.cos(knee))
    return kin.leg(thigh, knee, knee - thigh)


def plan_kick(geo: LegGeometry, leading: str, dx_m: float, gap_est_m: float,
              through_m: float) -> KickPlan:
    """The kick's geometry from the stance (``dx_m`` ankle to ankle) and the seen gap."""
    centre = 0.5 * (geo.ankle_to_toe_m - geo.ankle_to_heel_m)
    legs = geo.thigh_m + geo.shank_m
    stand_z = math.sqrt(max(legs**2 - (dx_m / 2) ** 2, 0.0))
    pelvis_z = min(stand_z, math.sqrt(legs**2 - (dx_m + centre) ** 2)) - 0.04
    reach = math.sqrt(max(legs**2 - (pelvis_z - 0.03) ** 2, 0.0)) * 0.98 + centre
    hit = min(gap_est_m + through_m, reach)  # the kicking toe `through_m` past the surface
    end_z = math.sqrt(legs**2 - centre**2) - 0.005
    # the pelvis over the stance ankle, 0.03 m behind its sole's centre: the swinging leg
    # carries the centre of mass forward (over the sole's centre, 4 of 20 kicks toppled)
    return KickPlan(leading, dx_m, hit, 0.0, pelvis_z, stand_z, end_z)


def kick_pose(geo: LegGeometry, kp: KickPlan, phase: str, b: float) -> dict[str, kin.Leg]:
    """Both legs' URDF targets at blend ``b`` (0..1) of ``phase``."""
    lerp = lambda a, z: a + kin.smoothstep(b) * (z - a)  # noqa: E731
    px0, px1 = -kp.dx_m / 2, kp.pelvis_x_m
    lift = 0.05
    pelvis = {"shift": (lerp(px0, px1), lerp(kp.stand_z_m, kp.pelvis_z_m)),
              "stand": (px1, lerp(kp.pelvis_z_m, kp.end_z_m))}.get(phase, (px1, kp.pelvis_z_m))
    foot = {"shift": (-kp.dx_m, 0.0), "lift": (-kp.dx_m, lerp(0.0, lift)),
            "swing": (lerp(-kp.dx_m, kp.hit_x_m), lift - 0.02 * math.sin(math.pi * b)),
            "back": (lerp(kp.hit_x_m, 0.0), lift),
            "lower": (0.0, lerp(lift, 0.0)), "stand": (0.0, 0.0)}[phase]
    px, pz = pelvis
    kicker = OTHER[kp.leading]
    return {kp.leading: leg_ik(geo, -px, pz),
            kicker: leg_ik(geo, foot[0] - px, pz - foot[1])}


PHASE_S = {"shift": 1.2, "lift": 0.3, "swing": 0.3, "back": 0.5, "lower": 0.3, "stand": 1.0}
BALL_STILL_MPS = 0.02


def kick(task, cfg, after_tick=lambda: None) -> dict:
    """Kick from the reached stop of ``task`` (a ``task.ThesisWalk``), then watch the ball roll.

    The plan comes from the robot's own estimates (the controller's stance by leg FK, its
    odometry and last aim); each step holds a pose through the task (``ThesisWalk.hold``).
    Returns the kick's record: whether the foot touched the ball, how far the ball rolled
    (m, simulation truth) and for how long, and a fall with its reason (the kick ends there).
    """
    world = task.world
    geo, dt = world.geometry, world.physics.time_step_s
    leading, dx = task.stance()  # the last foot to land: nearest the ball
    p = task.progress()
    gap_est = (p.aim_toe_x_m + cfg.band_centre_m - p.toe_x_m) if p.aim_toe_x_m is not None \
        else 0.0
    kp = plan_kick(geo, leading, dx, gap_est, cfg.kick_through_m)
    ball0 = world.ball_position()
    touched, t0 = False, world.sim_time_s
    for phase in PHASES:
        n = max(1, round(PHASE_S[phase] / dt))
        for i in range(n):
            if not task.hold(kick_pose(geo, kp, phase, (i + 1) / n), "kick"):
                return _record(world, kp, ball0, touched, t0, task.fall, phase, False)
            touched = touched or world.ball_touched()
            after_tick()
    final, last = kick_pose(geo, kp, "stand", 1.0), world.ball_position()
    for _ in range(round(cfg.kick_roll_max_s / dt)):
        if not task.hold(final, "kick"):
            return _record(world, kp, ball0, touched, t0, task.fall, "stand", False)
        after_tick()
        now = world.ball_position()
        if float(math.dist(now[:2], last[:2])) / dt < BALL_STILL_MPS:
            return _record(world, kp, ball0, touched, t0, None, None, True)
        last = now
    return _record(world, kp, ball0, touched, t0, None, None, False)


def _record(world, kp: KickPlan, ball0, touched: bool, t0: float, fall: str | None,
            phase: str | None, ball_still: bool) -> dict:
    ball1 = world.ball_position()
    return {
        "leg": OTHER[kp.leading], "touched": bool(touched),
        "roll_m": float(math.dist(ball1[:2], ball0[:2])),
        "ball_still": ball_still,  # else still rolling after walk.kick_roll_max_s
        "seconds": float(world.sim_time_s - t0),
        "fell": fall is not None, "fall_reason": fall, "fell_in_phase": phase,
        "aim_ankle_x_m": kp.hit_x_m, "stance_dx_m": kp.dx_m,
    }
