"""`biped reproduce --study walk`: the plan, a small study through the CLI, resume, the report,
and a walk task shipped as the Ray engine ships it (node side, then driver side; no Ray)."""

import json
from pathlib import Path

from biped_cli.experiments.cluster import run_shipped, tables_to_ship, write_back
from biped_cli.experiments.sweep import SweepOptions, plan, to_run
from biped_cli.experiments.walkstudy import GAPS_M, START_TOE_M, positions
from biped_cli.learning.store import LookupStore


def test_the_grid_is_documented_and_no_two_walks_share_a_folder(config):
    grid = positions(config.vision.ball_radius_m)
    assert len(grid) == 20 and grid == tuple(sorted(grid))  # nearest first
    gaps = [x - START_TOE_M - config.vision.ball_radius_m for x, _ in grid]
    assert min(gaps) >= 0.8 - 0.005 and max(gaps) <= 3.0 + 0.005 and len(GAPS_M) == 20
    assert all(abs(y) <= 0.1 for _, y in grid)
    tasks = plan(config, SweepOptions(results=Path("r"), seeds=3, study="walk"))
    specs = [s for t in tasks for s in t]
    # 20 positions x 3 seeds, x (2 trajectories of the thesis robot + the free walk)
    assert len(tasks) == 60 and len(specs) == 180
    assert len({s.folder for s in specs}) == 180
    assert len({s.store for s in specs}) == 60  # one store per task: no shared SQLite file
    thesis = [s for s in specs if not s.free]
    assert {s.config.walk.trajectory for s in thesis} == {"tables", "gait"}
    assert {s.config.walk.robot for s in thesis} == {"thesis10"}
    assert {s.config.walk.guide_mode for s in thesis} == {"sagittal"}
    assert {s.folder.parent.name for s in specs} == {"seed-00", "seed-01", "seed-02"}
    # thesis + forgetting only: the walks are a study of their own
    assert not [s for t in plan(config, SweepOptions(seeds=1)) for s in t if s.phase == "walk"]


def test_the_study_walks_both_robots_whatever_the_configs_robot(config):
    import dataclasses

    for robot in ("biped12", "thesis10"):
        asked = dataclasses.replace(config, walk=dataclasses.replace(config.walk, robot=robot))
        tasks = plan(asked, SweepOptions(results=Path("r"), seeds=2, study="walk",
                                         walk_positions=3))
        free = [s for t in tasks for s in t if s.free]
        assert len(tasks) == len(free) == 6  # 3 positions x 2 seeds, one free walk each
        assert all(s.folder.name.startswith("walk-biped12-none-") for s in free)
        assert all(s.outputs == (s.folder,) for s in free)  # no sighting: it looks itself
        assert all(t[-1].free and not any(s.free for s in t[:-1]) for t in tasks)


def test_a_small_walk_study_runs_resumes_and_is_reported(cli, tmp_path):
    no_film = tmp_path / "no-film.yaml"  # the study is scored from run.json: no walk.gif
    no_film.write_text("walk:\n  gif_fps: 0\n")
    args = ("reproduce", "--study", "walk", "--walk-positions", "1", "--jobs", "1",
            "--no-report", "--results", tmp_path / "r", "--config", no_film)
    code, out, err = cli(*args)
    assert code == 0, err
    assert "3 runs: 3 ran, 0 already complete" in out  # one position: both robots' walks
    walks = sorted((tmp_path / "r").glob("seed-00/walk-*/run.json"))
    assert len(walks) == 3
    infos = [json.loads(p.read_text()) for p in walks]
    assert sorted(i["trajectory"] for i in infos) == ["free walker", "gait", "tables"]
    assert sorted(i["robot"] for i in infos) == ["biped12", "thesis10", "thesis10"]
    assert all(i["outcome"] == "reached" and i["falls"] == 0 for i in infos)
    assert len({tuple(i["ball_xy_m"]) for i in infos}) == 1
    code, out, err = cli(*args)  # resume: everything is complete
    assert code == 0, err
    assert "3 runs: 0 ran, 3 already complete" in out
    code, out, err = cli("report", "--results", tmp_path / "r")
    assert code == 0, err
    md = (tmp_path / "r" / "report" / "report.md").read_text()
    assert "Chapter 8: the walk to the ball" in md and "2 walks: 1 ball positions" in md
    assert "| tables | 1 | 1 | 0 |" in md and "| gait | 1 | 1 | 0 |" in md
    assert "heading error" in md and "walk-biped12-none-" in md  # the free walk, beside them


def test_a_shipped_walk_lands_in_the_drivers_folder_and_store(config, tmp_path):
    import dataclasses

    # no film: the shipping is what is checked, not the walk's GIF
    config = dataclasses.replace(config, walk=dataclasses.replace(config.walk, gif_fps=0.0))
    (task,) = plan(config, SweepOptions(results=tmp_path, study="walk", walk_positions=1))
    task = task[:1]  # the tables walk: it learns its segment tables
    todo = to_run(task)
    write_back(task, run_shipped(task, todo, tables_to_ship(task, todo), "biped test"))
    (spec,) = task
    info = json.loads((spec.folder / "run.json").read_text())
    assert info["outcome"] == "reached" and info["phase"] == "learning"
    assert Path(info["detection_folder"]).parent == spec.results
    assert all(out.is_dir() for out in spec.outputs)
    stored = LookupStore(spec.store).keys()
    assert len(stored) == info["tables"]["learned"] == 28
    assert {row["run_dir"] for row in stored} == {str(spec.folder)}
    assert to_run(task) == (False,)
