"""What the free-walking robot senses, and what it estimates from that.

Sensors (``Senses.read``): joint encoders with noise, an IMU (torso attitude with a bias
drawn once per walk plus noise, and gyro rates with noise) and the soles' force sensors
(normal force per foot). Every draw comes from the walk's own generator, so a seed gives the
same readings. Simulator truth never reaches the controller: the estimator (``Estimator``)
turns readings into the robot's belief of where its feet and its centre of mass are, by leg
kinematics of the encoders, from the foot it stands on (odometry of the feet).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_discrete_are

from biped_cli.config.freewalk import FreeWalkConfig
from biped_cli.locomotion.bodymodel import BodyModel
from biped_cli.locomotion.footsteps import Footstep, wrap
from biped_cli.locomotion.legik import from_urdf, rot_x, rot_y, rot_z
from biped_cli.sim.freeworld import FreeWorld
from biped_cli.sim.model import OTHER, SIDES


@dataclass(frozen=True)
class Reading:
    """One instant's sensor readings."""

    t_s: float
    legs: dict[str, tuple[float, ...]]  # encoder angles per leg (right-handed IK convention)
    q: dict[str, float]  # encoder angles by URDF joint name (rad)
    roll: float  # IMU attitude (rad)
    pitch: float
    gyro: np.ndarray  # IMU rates (rad/s), torso frame
    force_n: dict[str, float]  # sole force sensors (N)
    cop_local_m: dict[str, np.ndarray | None]  # centre of pressure in each foot's frame (m)


def tilt(rot: np.ndarray) -> tuple[float, float, float]:
    """Roll, pitch and yaw (rad) of a rotation (z-y-x Euler angles)."""
    return (math.atan2(rot[2, 1], rot[2, 2]), math.asin(-max(-1.0, min(1.0, rot[2, 0]))),
            math.atan2(rot[1, 0], rot[0, 0]))


class Senses:
    """The robot's sensors on one world, with seeded noise and bias."""

    def __init__(self, world: FreeWorld, cfg: FreeWalkConfig, rng: np.random.Generator) -> None:
        self.world, self.cfg, self.rng = world, cfg, rng
        self.bias = rng.normal(0.0, math.radians(cfg.imu_bias_deg), 2)
        self.gyro_bias = rng.normal(0.0, math.radians(cfg.gyro_bias_deg_s), 3)

    def read(self) -> Reading:
        """Read every sensor once."""
        c, rng, w = self.cfg, self.rng, self.world
        q = w.joint_angles_rad()
        enc = math.radians(c.encoder_noise_deg)
        if enc > 0:
            q = {n: v + float(rng.normal(0.0, enc)) for n, v in q.items()}
        _, rot, _, ang = w.base_state()
        roll, pitch, _ = tilt(rot)
        imu = math.radians(c.imu_noise_deg)
        roll += self.bias[0] + float(rng.normal(0.0, imu))
        pitch += self.bias[1] + float(rng.normal(0.0, imu))
        gyro = rot.T @ ang + self.gyro_bias + rng.normal(0.0, math.radians(c.gyro_noise_deg_s), 3)
        feet = w.feet()
        cop = {}
        for s in SIDES:
            f = feet[s]
            cop[s] = None if f.cop_m is None else f.rotation.T @ (f.cop_m - f.ankle_m) + (
                rng.normal(0.0, c.cop_noise_m, 3))
        return Reading(w.sim_time_s, {s: from_urdf(s, q) for s in SIDES}, q, roll, pitch, gyro,
                       {s: feet[s].force_n for s in SIDES}, cop)


def rotation_of(v: np.ndarray) -> np.ndarray:
    """The rotation (3x3) by the rotation vector ``v`` (rad; Rodrigues)."""
    a = float(np.linalg.norm(v))
    if a < 1e-12:
        return np.eye(3)
    k = np.asarray(v, float) / a
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(a) * kx + (1.0 - math.cos(a)) * (kx @ kx)


def lipm_kalman_gain(dt_s: float, w: float, q_acc: float, r_pos: float) -> np.ndarray:
    """Steady-state Kalman gain (2,) of a CoM axis [c, c'] of the pendulum, measured in c."""
    a = np.array([[1.0 + 0.5 * (w * dt_s) ** 2, dt_s], [w * w * dt_s, 1.0]])
    g = np.array([[0.5 * dt_s * dt_s], [dt_s]])
    q = q_acc**2 * (g @ g.T)
    h = np.array([[1.0, 0.0]])
    p = solve_discrete_are(a.T, h.T, q, np.array([[r_pos**2]]))
    return (p @ h.T / ((h @ p @ h.T)[0, 0] + r_pos**2)).ravel()


class Estimator:
    """The robot's belief: its feet on the ground (x, y, yaw of each ankle point), its torso
    attitude and its centre of mass, from the stance foot up through the encoders.

    The heading is the gyro's integrated yaw rate (turning soles slip in yaw, so the feet's
    own headings would drift); roll and pitch are the IMU's attitude.

    The CoM's position from the encoders and the IMU is noisy, and differencing it would make
    its velocity noisier still; a steady-state Kalman filter on the pendulum (driven by the
    ZMP the pattern asks for) smooths both."""

    def __init__(self, body: BodyModel, feet: dict[str, Footstep], ankle_h_m: float,
                 dt_s: float, w: float, q_acc: float = 2.0, r_pos: float = 0.004) -> None:
        self.body, self.feet, self.ankle_h = body, dict(feet), ankle_h_m
        self.dt, self.w = dt_s, w
        self.gain = lipm_kalman_gain(dt_s, w, q_acc, r_pos)
        self.com: np.ndarray | None = None
        self.vel = np.zeros(3)
        self.raw_com = np.zeros(3)
        self.torso_rot = np.eye(3)
        self.torso_pos = np.zeros(3)
        self.yaw = 0.0
        self.roll = self.pitch = 0.0
        self.attitude_tau_s = 0.0  # the attitude filter's time constant (s; 0: the IMU's)

    def _attitude(self, r: Reading) -> None:
        """The torso's attitude: the gyro's rates integrated, roll and pitch drawn toward the
        IMU's with the time constant ``attitude_tau_s`` (a complementary filter: the gyro
        is smooth, the IMU's attitude is noisy from reading to reading but does not drift;
        0: the IMU's attitude as read). The heading is the gyro's alone."""
        if self.attitude_tau_s <= 0:
            tilted = rot_y(r.pitch) @ rot_x(r.roll)
            self.yaw += float((tilted @ r.gyro)[2]) * self.dt
            self.roll, self.pitch = r.roll, r.pitch
            self.torso_rot = rot_z(self.yaw) @ tilted
            return
        roll, pitch, self.yaw = tilt(self.torso_rot @ rotation_of(r.gyro * self.dt))
        k = min(1.0, self.dt / self.attitude_tau_s)
        self.roll, self.pitch = roll + k * wrap(r.roll - roll), pitch + k * (r.pitch - pitch)
        self.torso_rot = rot_z(self.yaw) @ rot_y(self.pitch) @ rot_x(self.roll)

    def _foot_in_torso(self, side: str, legs) -> tuple[np.ndarray, np.ndarray]:
        return self.body.frames(side, legs[side])["foot"]

    def zmp(self, r: Reading) -> np.ndarray | None:
        """The measured ZMP (x, y, m): the feet's force-weighted centres of pressure, placed
        where the robot believes its feet are; None with no foot loaded."""
        total, acc = 0.0, np.zeros(2)
        for side, local in r.cop_local_m.items():
            f = r.force_n[side]
            if local is None or f <= 1.0:
                continue
            foot = self.feet[side]
            c, s = math.cos(foot.yaw), math.sin(foot.yaw)
            acc += f * np.array([foot.x + c * local[0] - s * local[1],
                                 foot.y + s * local[0] + c * local[1]])
            total += f
        return acc / total if total > 0 else None

    def update(self, r: Reading, stance: str) -> None:
        """New readings while standing on ``stance`` (its pose is taken as known)."""
        ankle_t, _ = self._foot_in_torso(stance, r.legs)
        foot = self.feet[stance]
        self._attitude(r)
        ankle_w = np.array([foot.x, foot.y, self.ankle_h])
        self.torso_pos = ankle_w - self.torso_rot @ ankle_t
        com = self.torso_pos + self.torso_rot @ self.body.com(r.legs)
        self.raw_com = com
        if self.com is None:
            self.com = com.copy()
            return
        dt, w = self.dt, self.w
        zmp = self.zmp(r)
        p = self.com[:2] if zmp is None else zmp
        acc = w * w * (self.com[:2] - p)
        c = self.com[:2] + self.vel[:2] * dt + 0.5 * acc * dt * dt
        v = self.vel[:2] + acc * dt
        err = com[:2] - c
        self.com = np.array([*(c + self.gain[0] * err), com[2]])
        self.vel = np.array([*(v + self.gain[1] * err), 0.0])

    def landed(self, r: Reading, side: str) -> Footstep:
        """``side`` has touched down: its position from the other foot by the encoders, its
        heading from the gyro's and the encoders' (odometry)."""
        other = OTHER[side]
        a_o, _ = self._foot_in_torso(other, r.legs)
        a_s, r_s = self._foot_in_torso(side, r.legs)
        rel = self.torso_rot @ (a_s - a_o)
        base = self.feet[other]
        step = Footstep(side, base.x + float(rel[0]), base.y + float(rel[1]),
                        wrap(tilt(self.torso_rot @ r_s)[2]))
        self.feet[side] = step
        return step

    def foot_tilt(self, r: Reading, side: str) -> tuple[float, float]:
        """Estimated roll and pitch (rad) of a foot in the world: IMU attitude and encoders."""
        _, foot_rt = self._foot_in_torso(side, r.legs)
        roll, pitch, _ = tilt(rot_y(self.pitch) @ rot_x(self.roll) @ foot_rt)
        return roll, pitch
