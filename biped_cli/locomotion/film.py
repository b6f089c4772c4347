"""The guided walk's film, drawn by a second process while this one steps the physics.

TinyRenderer holds the GIL, so a thread cannot draw while PyBullet steps; a process on the
other core can. At each film time the walk sends where every body is (``WalkWorld.pose``) and
where the torso camera looks; the crew's own world, built from the same config, is set to
that pose and draws the side view, and its own camera scene the live panel, exactly as the
walk's world and eyes would (the same bytes: ``tests/test_film.py``). The frames come back
when they are first read (``PendingFilm``): the walk writes its other files meanwhile, and
walk.gif last.

The crew is ``python -m biped_cli.locomotion.film`` (``locomotion.crew``: two pipes, pickled
requests in and the frames out; it ends when its input closes).
"""

from __future__ import annotations

import contextlib
import pickle
import time
import weakref
from collections.abc import Sequence

import numpy as np

from biped_cli.locomotion.crew import Crew, answer, serve

Frame = tuple[float, np.ndarray, "np.ndarray | None"]  # time (s), side view, camera panel


class FilmCrew:
    """A second process drawing the walk's film frames; ``frames()`` gathers them."""

    def __init__(self, config, motors, guide: bool, ball_xy, live: bool, view: dict) -> None:
        """The crew's world: ``config``'s physics with ``motors`` and the guide (``guide``), a
        ball at ``ball_xy`` (or none), the camera panel with ``live``, the side ``view``."""
        self._crew = Crew("biped_cli.locomotion.film", "film renderer",
                          (config, motors, guide, ball_xy, live, view))
        self._proc = self._crew._proc

    def shoot(self, t_s: float, pose: tuple, camera: tuple | None) -> None:
        """Ask for the frame at ``t_s``: the world's ``pose()`` and, for the live panel, the
        camera's (ball xy or None, eye, target, up)."""
        self._crew.send((t_s, pose, camera))

    def frames(self) -> list[Frame]:
        """Every frame asked for, in order (waits for the last to be drawn)."""
        self._crew.end_input()
        frames = self._crew.receive()
        self._crew.handed = True
        return frames

    def close(self) -> None:
        """End the crew (killed at once unless it has handed its frames back)."""
        self._crew.close()


class PendingFilm(Sequence):
    """A walk's film while its crew may still be drawing: the frames are gathered when first
    read, and the crew is then ended (or when this is dropped unread); ``wait_s`` is how long
    that read waited for the crew."""

    def __init__(self, crew: FilmCrew) -> None:
        self._crew, self._frames, self.wait_s = crew, None, 0.0
        self._end = weakref.finalize(self, crew.close)

    def _gathered(self) -> list[Frame]:
        if self._frames is None:
            t0 = time.perf_counter()
            try:
                self._frames = self._crew.frames()
            finally:
                self._end()
            self.wait_s = time.perf_counter() - t0
        return self._frames

    def __getitem__(self, index):
        return self._gathered()[index]

    def __len__(self) -> int:
        return len(self._gathered())

    def close(self) -> None:
        """End the crew now, unread frames and all."""
        self._end()


def _crew(inp, out) -> None:
    """The second process: build the world, draw each frame asked for, hand them back."""
    from biped_cli.sim.scene import SceneRenderer
    from biped_cli.sim.walkworld import WalkWorld

    config, motors, guide, ball_xy, live, view = pickle.load(inp)
    w, h = config.walk.gif_size_px
    frames: list[Frame] = []
    with WalkWorld(config.physics, motors, guide) as world:
        if ball_xy is not None:
            world.add_ball(float(ball_xy[0]), float(ball_xy[1]), config.vision.ball_radius_m,
                           config.walk.ball_mass_kg)
        if config.vision.paint_ground:
            world.paint_ground()  # this world only draws
        with SceneRenderer(config.vision) if live else contextlib.nullcontext() as camera:
            while (ask := pickle.load(inp)) is not None:
                t, pose, cam = ask
                world.set_pose(pose)
                panel = None if not live or cam is None else camera.render(
                    cam[0], eye=cam[1], target=cam[2], up=cam[3], width=w, height=h).rgb
                frames.append((t, world.render_side(w, h, **view), panel))
    answer(out, frames)


if __name__ == "__main__":
    serve(_crew)
