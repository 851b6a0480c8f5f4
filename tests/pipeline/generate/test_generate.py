"""Demo generation trials: determinism across workers, ablation switches, failure reasons
(the stage end to end, resumed, sharded and its dataset: tests/stages/test_generate_demos.py)."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from pipeline.artifacts.mcap_episode import read_episode, read_episode_meta
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.generate.run import prepare_trials_dir, run_trials, trial_mcap
from pipeline.generate.runner import build_runner
from tests.conftest import load_config

TASK = "push_button"


@pytest.fixture(scope="module")
def annotated(annotated_root):
    """A scratch artifacts root with push_button's source demo and its annotation."""
    return annotated_root(TASK)


def _run(annotated, tmp_path, *overrides, trials=3):
    cfg = load_config(
        f"task={TASK}",
        "profile=smoke",
        f"generate_demos.max_trials={trials}",
        f"generate_demos.num_demos={trials}",
        *overrides,
    )
    paths = ArtifactPaths(annotated, TASK)
    out = tmp_path / "trials"
    prepare_trials_dir(out, "test")
    make = functools.partial(build_runner, cfg, str(paths.annotate_skills.skills),
                             str(paths.annotate_skills.episode))  # fmt: skip
    return run_trials(make, out, cfg.generate_demos), out


def test_trials_are_the_same_whatever_the_worker_count(annotated, tmp_path):
    one, dir1 = _run(annotated, tmp_path / "w1", "generate_demos.keep_rejected=true", trials=2)
    two, dir2 = _run(
        annotated,
        tmp_path / "w2",
        "generate_demos.keep_rejected=true",
        "generate_demos.num_workers=2",
        trials=2,
    )
    assert sorted(one) == sorted(two) == [0, 1]
    for i in one:
        assert (one[i].accepted, one[i].reason, one[i].seed) == (two[i].accepted, two[i].reason, two[i].seed)
        a = read_episode(trial_mcap(dir1, i)).streams["/state/qpos"].data
        b = read_episode(trial_mcap(dir2, i)).streams["/state/qpos"].data
        assert np.array_equal(a, b)
        # each trial records what made it: task, seed, trial index and the generation settings
        meta = read_episode_meta(trial_mcap(dir1, i))
        assert (meta.task, meta.seed, meta.extra["trial"]) == (TASK, one[i].seed, i)
        assert meta.config["task"]["name"] == TASK and meta.config["generate_demos"]["motion_noise"] > 0
        assert {"sim", "robot", "control"} <= set(meta.config) and "artifacts_root" not in meta.config
        assert "num_workers" not in meta.config["generate_demos"]  # not what made it: same bytes
        assert trial_mcap(dir1, i).read_bytes() == trial_mcap(dir2, i).read_bytes()
    assert any(r.accepted for r in one.values())


def test_ablations_change_behaviour_and_failures_are_named(annotated, tmp_path):
    _base, d0 = _run(annotated, tmp_path / "base", "generate_demos.keep_rejected=true", trials=1)
    _quiet, d1 = _run(
        annotated,
        tmp_path / "quiet",
        "generate_demos.keep_rejected=true",
        "generate_demos.motion_noise=0.0",
        trials=1,
    )
    _still, d2 = _run(annotated, tmp_path / "still", "generate_demos.keep_rejected=true",
                     "generate_demos.init_noise.joint=0.0", "generate_demos.init_noise.base_xy=0.0",
                     "generate_demos.init_noise.base_yaw_deg=0.0", trials=1)  # fmt: skip
    q = [read_episode(trial_mcap(d, 0)).streams["/state/qpos"].data for d in (d0, d1, d2)]
    assert not np.array_equal(q[0][-1], q[1][-1]), "motion noise off changes the motion"
    assert not np.array_equal(q[0][0], q[2][0]), "initial-state noise off changes the start"
    stay, _ = _run(annotated, tmp_path / "stay", "generate_demos.locomotion_interleaving=false", trials=1)
    assert not stay[0].accepted and stay[0].reason in ("ik_infeasible", "predicate_false")
    assert stay[0].detail or stay[0].reason == "predicate_false"
    cfg = load_config(f"task={TASK}", "profile=smoke", "generate_demos.collision_check=false")
    paths = ArtifactPaths(annotated, TASK)
    runner = build_runner(cfg, str(paths.annotate_skills.skills), str(paths.annotate_skills.episode))
    assert runner.checker is None


def test_a_solver_that_raises_rejects_only_its_trial(annotated, tmp_path, monkeypatch):
    """placo raising inside a trial (a planner's spline, seen once in 20 trials) is that trial's
    failure, "error" with the message, not the end of the run: the same seed would raise again."""
    cfg = load_config(f"task={TASK}", "profile=smoke")
    paths = ArtifactPaths(annotated, TASK)
    runner = build_runner(cfg, str(paths.annotate_skills.skills), str(paths.annotate_skills.episode))

    def boom(*args, **kwargs):
        raise RuntimeError("Trying to add a point in a cublic spline before a previous one")

    monkeypatch.setattr(runner.controller, "walk_to", boom)
    result = runner.run(0, tmp_path / "trial.mcap")
    assert not result.accepted and result.reason == "error"
    assert "cublic spline" in result.detail
    monkeypatch.undo()
    assert runner.run(1, tmp_path / "next.mcap").reason != "error"
