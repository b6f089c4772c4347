"""``biped/Approach-v0`` and ``biped/ApproachContinuous-v0``: the approach to the ball as a
Gymnasium environment (issue 17), the same task ``biped walk --robot biped12`` learns.

The environment is built once per ball position: the free walker (biped12, vision, noisy
sensors) walks its normal plan to the hand-over touchdown (``locomotion.approach``). Every
``reset`` starts again from that touchdown (PyBullet's snapshot), with sensor noise drawn from
the environment's generator; every ``step`` takes one decision and runs the physics to the
next touchdown.

* Observation (``Box``, 9 floats, all the robot's own estimates): the remaining distance to
  the stop aim (m), the ball's bearing from the walking heading (rad), the torso's roll and
  pitch (rad, IMU), its rates (rad/s, gyro x, y, z) and the two soles' contacts (0/1, force
  sensors).
* Action: ``Discrete(n)`` (stop, then the task's step lengths, longest first) or, in the
  continuous variant, ``Box([0], [max step])``: the next step's length in m, a length below
  ``STOP_BELOW_M`` stops.
* Reward: ``exp(-rate |gap - aim| / bin)`` at a clean stop from the true gap, else 0.
* Terminated on the stop (once the robot stands), a fall, a touched ball or a lost ball;
  truncated after ``task.max_decisions`` decisions.

The registration names this module by string (``envs.registration``), so ``biped_cli.envs``
never imports the walker; it sits with the experiments because it puts the walker, the
vision's reference image and the task together.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from biped_cli.config import resolve
from biped_cli.errors import ConfigError
from biped_cli.experiments.approach import stop_reward
from biped_cli.experiments.detection import load_reference
from biped_cli.learning.approach import ApproachTask
from biped_cli.locomotion.approach import ApproachPolicy, ApproachWorld, ended
from biped_cli.locomotion.freesense import tilt

STOP_BELOW_M = 0.03  # the continuous variant: a step shorter than this is the stop
CONTACT_N = 20.0  # a sole carrying more than this (N) is in contact
#: the observation's bounds (the values are clipped to them): remaining m, bearing, roll and
#: pitch (rad), the three rates (rad/s), the two contacts
OBS_LOW = np.array([-5.0, -math.pi, -math.pi, -math.pi, -50.0, -50.0, -50.0, 0.0, 0.0])
OBS_HIGH = np.array([10.0, math.pi, math.pi, math.pi, 50.0, 50.0, 50.0, 1.0, 1.0])


class _Pause(ApproachPolicy):
    """Hands every touchdown's decision to the environment's ``step``."""

    def touchdown(self, m) -> bool:
        if self.stopped:
            self.hold(m)
            return False
        if m.ball_est is None:
            return False
        self.over(m)  # the ball touched, or out of decisions: ``ended`` says so
        return True


class ApproachEnv(gym.Env):
    """One ball position's approach on the physics robot; see the module's docstring."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, ball=(2.0, 0.0), seed: int = 0, config=None, continuous: bool = False,
                 render_mode: str | None = None, task: ApproachTask | None = None) -> None:
        super().__init__()
        if render_mode not in (None, "rgb_array"):
            raise ConfigError(f"render_mode must be 'rgb_array' or None, got {render_mode!r}")

        self.render_mode, self.continuous = render_mode, continuous
        self.task = task or ApproachTask()
        self.cfg = resolve(config, {"run": {"seed": seed}, "walk": {"robot": "biped12"}})
        self.world = ApproachWorld(self.cfg, tuple(ball), load_reference(self.cfg.vision),
                                   self.task)
        if not self.world.handed_over:
            self.world.__exit__(None, None, None)
            raise ConfigError(f"the walk to the ball at {ball} never came within "
                              f"{self.task.start_m} m of the aim; no approach to learn")
        self.observation_space = spaces.Box(OBS_LOW, OBS_HIGH, dtype=np.float64)
        self.action_space = (spaces.Box(0.0, max(self.task.steps_m), shape=(1,),
                                        dtype=np.float64) if continuous
                             else spaces.Discrete(self.task.n_actions))
        self.m = None
        self._last = None

    def _observe(self) -> np.ndarray:
        m = self.m
        pol: ApproachPolicy = m.policy
        remaining = pol.remaining_m(m) if m.ball_est is not None else math.nan
        frame_yaw = m.est.feet[m.ctl.support].yaw
        d = m.ball_est - m.frame_xy() if m.ball_est is not None else np.zeros(2)
        bearing = math.atan2(math.sin(math.atan2(d[1], d[0]) - frame_yaw),
                             math.cos(math.atan2(d[1], d[0]) - frame_yaw))
        roll, pitch, _ = tilt(m.est.torso_rot)
        r = self._last
        gyro = np.zeros(3) if r is None else np.asarray(r.gyro, float)
        contact = [0.0, 0.0] if r is None else [float(r.force_n[s] > CONTACT_N)
                                                for s in ("left", "right")]
        obs = np.array([remaining, bearing, roll, pitch, *gyro, *contact], dtype=np.float64)
        return np.clip(np.nan_to_num(obs, nan=OBS_HIGH[0]), OBS_LOW, OBS_HIGH)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        noise = int(self.np_random.integers(2**31))
        self.m = self.world.fork(_Pause(self.task, None), noise=noise)
        read = self.m.senses.read

        def keep_last():  # the observation's rates and contacts: the mission's own reading
            self._last = read()
            return self._last

        self.m.senses.read = keep_last
        obs = self._observe()
        return obs, {"remaining_m": float(obs[0])}

    def step(self, action):
        m = self.m
        if m is None:
            raise ConfigError("call reset() before step()")
        pol: ApproachPolicy = m.policy
        remaining = pol.remaining_m(m)
        if self.continuous:
            length = float(np.clip(np.asarray(action, float).reshape(-1)[0], 0.0,
                                   max(self.task.steps_m)))
            a = self.task.stop if length < STOP_BELOW_M else self.task.step_action(int(
                np.argmin([abs(s - length) for s in self.task.steps_m])))
            pol.decide(m, a, remaining, None if a == self.task.stop else length)
        else:
            pol.decide(m, int(action), remaining)
        m.halt = False
        m.run(None, self.cfg.run.seed)
        if m.halt and pol.ended is None:  # the next touchdown: the next decision
            return self._observe(), 0.0, False, False, {"remaining_m": pol.remaining_m(m)}
        how = ended(m)
        result = self.world.score(m)
        reward = stop_reward(how, result, self.task, self.cfg)
        info = {"ended": how, "gap_m": result.stop_gap_m, "outcome": result.outcome.value}
        return self._observe(), float(reward), how != "timeout", how == "timeout", info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        w, h = self.cfg.walk.gif_size_px
        return self.world.world.render_follow(w, h)

    def close(self) -> None:
        if self.world is not None:
            self.world.__exit__(None, None, None)
            self.world = None
