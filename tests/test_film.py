"""The walk's film drawn by a second process (``locomotion.film``): the same pixels as the
walk's own world would draw, and no process left behind."""

from __future__ import annotations

import numpy as np
import pytest

from biped_cli.config import resolve
from biped_cli.errors import FilmError
from biped_cli.locomotion.film import FilmCrew
from biped_cli.locomotion.walking import FILM_VIEW, motors
from biped_cli.sim.scene import SceneRenderer
from biped_cli.sim.walkworld import WalkWorld

BALL = (1.6, 0.05)


def test_the_crews_frames_are_the_walks_own_pixels():
    config = resolve(None, {"walk": {"robot": "thesis10"}})
    w, h = config.walk.gif_size_px
    here, theirs = [], None
    with WalkWorld(config.physics, motors(config), True) as world, \
            WalkWorld(config.physics, motors(config), True) as drawn, \
            SceneRenderer(config.vision) as camera:
        for wld in (world, drawn):
            wld.add_ball(*BALL, config.vision.ball_radius_m, config.walk.ball_mass_kg)
        drawn.paint_ground()  # a world that only draws, as the crew's (vision.paint_ground)
        crew = FilmCrew(config, motors(config), True, BALL, True, FILM_VIEW)
        try:
            names = world.joint_names
            for k in range(3):  # a few poses: the legs moved, the robot fallen on
                world.drive({n: 0.2 * np.sin(k + i) for i, n in enumerate(names)})
                world.step(150)
                eye, fwd, up = world.camera_pose()
                ball = tuple(float(v) for v in world.ball_position()[:2])
                cam = (ball, tuple(eye), tuple(np.add(eye, fwd)), tuple(up))
                crew.shoot(world.sim_time_s, world.pose(), cam)
                drawn.set_pose(world.pose())
                side = drawn.render_side(w, h, **FILM_VIEW)
                live = camera.render(cam[0], eye=cam[1], target=cam[2], up=cam[3],
                                     width=w, height=h).rgb
                here.append((world.sim_time_s, side, live))
            theirs = crew.frames()
        finally:
            crew.close()
    assert len(theirs) == len(here) == 3
    for (ta, sa, la), (tb, sb, lb) in zip(here, theirs):
        assert ta == tb and sa.shape == (h, w, 3)
        assert np.array_equal(sa, sb) and np.array_equal(la, lb)
    assert crew._proc.returncode == 0


def test_a_crew_that_dies_is_one_error_and_closing_it_is_safe():
    config = resolve(None, {"walk": {"robot": "thesis10"}})
    crew = FilmCrew(config, motors(config), False, None, False, FILM_VIEW)
    crew._proc.kill()
    crew._proc.wait()
    with pytest.raises(FilmError, match="film renderer stopped"):
        for _ in range(2000):  # until the closed pipe says so
            crew.shoot(0.0, ((((0.0,) * 3), (0.0, 0.0, 0.0, 1.0)), (), None), None)
        crew.frames()
    crew.close()
    assert crew._proc.poll() is not None


def test_a_pending_film_is_gathered_when_read_and_its_crew_ended_either_way():
    """The walk hands its crew to a PendingFilm: the frames are waited for when first read
    (walk.gif is written last), and a film dropped unread ends its crew too."""
    from biped_cli.locomotion.film import PendingFilm

    config = resolve(None, {"walk": {"robot": "thesis10"}})
    with WalkWorld(config.physics, motors(config), True) as world:
        crews = [FilmCrew(config, motors(config), True, None, False, FILM_VIEW) for _ in "ab"]
        for crew in crews:
            for k in range(2):
                crew.shoot(0.1 * k, world.pose(), None)
        read, unread = (PendingFilm(crew) for crew in crews)
        assert read.wait_s == 0.0 and crews[0]._proc.poll() is None  # nothing waited yet
        assert len(read) == 2 and [f[0] for f in read] == [0.0, 0.1] and read.wait_s > 0.0
        assert crews[0]._proc.returncode == 0  # ended once it handed its frames over
        unread.close()
        assert crews[1]._proc.poll() is not None and unread.wait_s == 0.0
