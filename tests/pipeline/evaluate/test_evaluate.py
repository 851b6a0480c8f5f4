"""The evaluation harness: the replay policy reproduces generation's verdicts in closed loop
(the harness check), rollouts are the same whatever the worker count, a real LeRobot
checkpoint runs through select_action, and bad input fails in one line with nothing written."""

from __future__ import annotations

import functools
import json
import sys

import av
import numpy as np
import pytest

from pipeline.artifacts.mcap_episode import read_episode
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.errors import HoiforgeError
from pipeline.evaluate.run import evaluate
from pipeline.generate.run import prepare_trials_dir, run_trials
from stages import generate_demos
from tests.conftest import load_config, run_in
from tests.pipeline.evaluate.checkpoints import write_act_checkpoint

TASK = "push_button"
TRIALS = 2


@pytest.fixture(scope="module")
def generated(annotated_root):
    """push_button's smoke source and annotation plus generation trials 0..TRIALS-1."""
    root = annotated_root(TASK)
    cfg = load_config(f"task={TASK}", "profile=smoke", f"generate_demos.max_trials={TRIALS}",
                      f"generate_demos.num_demos={TRIALS}")  # fmt: skip
    paths = ArtifactPaths(root, TASK)
    prepare_trials_dir(paths.generate_demos.trials, "evaluate-test")
    make = functools.partial(generate_demos.build_runner, cfg, str(paths.annotate_skills.skills),
                             str(paths.annotate_skills.episode))  # fmt: skip
    results = run_trials(make, paths.generate_demos.trials, cfg.generate_demos)
    return root, results


def _cfg(root, *overrides):
    """The smoke config for ``root``; the replay policy unless ``overrides`` name one (the
    default, train_policy's, needs a trained checkpoint)."""
    task = [] if any(o.startswith("task=") for o in overrides) else [f"task={TASK}"]
    policy = [] if any(o.startswith("evaluate.policy=") for o in overrides) else ["evaluate.policy=replay"]
    return load_config(*task, "profile=smoke", f"artifacts_root={root}", *policy, *overrides)


def test_replay_success_is_generation_success(generated):
    root, results = generated
    # Generation judges a trial at its end, whenever that is (a walk that needed longer, 30 s
    # on push_button's trial 1): the horizon covers every trial, as the comparison needs.
    horizon = max(25.0, max(results[i].sim_s for i in range(TRIALS)) + 1.0)
    cfg = _cfg(root, f"evaluate.episodes={TRIALS}", "evaluate.num_workers=2", "evaluate.video.count=1",
               "evaluate.video.width=64", "evaluate.video.height=48", f"evaluate.horizon_s={horizon}")  # fmt: skip
    info = evaluate(cfg, ArtifactPaths(root, TASK))
    generation = [results[i].accepted for i in range(TRIALS)]
    assert [e["success"] for e in info["per_episode"]] == generation
    assert info["psr_ever"] == pytest.approx(sum(generation) / TRIALS)
    assert info["pc_success"] == pytest.approx(100 * sum(generation) / TRIALS)
    assert [e["episode_ix"] for e in info["per_episode"]] == list(range(TRIALS))
    assert [e["seed"] for e in info["per_episode"]] == [results[i].seed for i in range(TRIALS)]
    for e in info["per_episode"]:
        assert e["steps"] == round(horizon * cfg.sim.dataset_hz) or e["reason"] == "fell"
        assert (e["reason"] == "") == e["success"]
    out = ArtifactPaths(root, TASK).evaluate("replay")
    assert json.loads(out.eval_info.read_text()) == info
    assert json.loads(out.metrics.read_text())["psr_final"] == info["psr_final"]
    # The first rollout as video (both cameras, one frame per policy step) and every rollout
    # as an MCAP episode with body transforms (what Foxglove's 3D panel shows).
    assert info["video_paths"] == ["videos/episode_000000_third_person.mp4", "videos/episode_000000_ego.mp4"]
    with av.open(str(out.root / info["video_paths"][0])) as c:
        frames = [f.to_ndarray(format="rgb24") for f in c.decode(video=0)]
    assert len(frames) == info["per_episode"][0]["steps"] and frames[0].shape == (48, 64, 3)
    for i in range(TRIALS):
        ep = read_episode(out.episode(i))
        assert ep.meta.seed == results[i].seed and ep.meta.extra["success"] == generation[i]
        assert ep.transforms is not None and len(ep.streams["/action"].t) > 0


def test_rollouts_do_not_depend_on_workers(generated):
    """Episode 1 alone in this process starts as it did in a worker of the 2-worker run."""
    root, _ = generated
    paths = ArtifactPaths(root, TASK)
    full = read_episode(paths.evaluate("replay").episode(1)).streams["/state/qpos"]
    cfg = _cfg(root, "evaluate.episodes=1", "evaluate.first_episode=1", "evaluate.horizon_s=2",
               "evaluate.video.count=0", "evaluate.policy=replay")  # fmt: skip
    short_root = root / "short"
    short_root.mkdir(exist_ok=True)
    (short_root / TASK).mkdir(exist_ok=True)
    link = short_root / TASK / "generate_demos"
    if not link.exists():
        link.symlink_to(paths.generate_demos.root)
    evaluate(cfg, ArtifactPaths(short_root, TASK))
    short = read_episode(ArtifactPaths(short_root, TASK).evaluate("replay").episode(1)).streams["/state/qpos"]
    n = len(short.t)
    assert n > 50
    np.testing.assert_array_equal(short.data, full.data[:n])


@pytest.fixture(scope="module")
def act_checkpoint(tmp_path_factory):
    """A real (untrained, tiny) LeRobot ACT checkpoint for push_button's smoke dataset layout;
    small actions around the home pose's targets: the robot stands for the short rollout."""
    return write_act_checkpoint(tmp_path_factory.mktemp("act") / "pretrained_model", TASK, action_std=1e-3)


def test_lerobot_checkpoint_runs_closed_loop(generated, act_checkpoint):
    root, _ = generated
    cfg = _cfg(root, "evaluate.policy=act", f"evaluate.checkpoint={act_checkpoint}", "evaluate.episodes=1",
               "evaluate.horizon_s=0.4", "evaluate.video.count=0")  # fmt: skip
    info = evaluate(cfg, ArtifactPaths(root, TASK))
    (ep,) = info["per_episode"]
    assert ep["steps"] == 10 and ep["policy_s"] > 0 and ep["render_s"] > 0  # the ego camera was rendered for it
    assert info["policy"]["type"] == "act"
    acts = read_episode(ArtifactPaths(root, TASK).evaluate("act").episode(0)).streams["/action"].data
    assert np.all(np.isfinite(acts)) and np.abs(acts[-1] - acts[0]).max() > 0  # the policy's actions, executed


@pytest.mark.parametrize(
    ("overrides", "fragment"),
    [
        (["evaluate.policy=nope"], "evaluate.policy: 'nope' is not one of"),
        (["evaluate.episodes=0"], "evaluate.episodes: 0"),
        (["evaluate.policy=act", "evaluate.checkpoint=/nonexistent/pretrained_model"], "/nonexistent/pretrained_model"),
        (["evaluate.policy=diffusion", "CKPT"], "type is 'act', evaluate.policy asks for 'diffusion'"),
        (["evaluate.policy=act", "CKPT", "generate_demos.render.image_height=32"],
         "input_features.observation.images.ego has shape (3, 64, 64)"),
        (["task=box_lift", "evaluate.policy=act", "CKPT"], "trained on task 'push_button'"),
        (["evaluate.video.cameras=[nope]"], "evaluate.video.cameras: nope"),
        (["evaluate.execution.mode=nope"], "evaluate.execution.mode: 'nope' is not one of"),
        ([f"evaluate.episodes={TRIALS + 1}"], f"generate_demos did not run trial {TRIALS}"),
    ],
    ids=["unknown-policy", "zero-episodes", "missing-checkpoint", "other-type", "other-image-size", "other-task",
         "unknown-camera", "bad-execution", "past-the-trials"],
)  # fmt: skip
def test_bad_input_is_one_line_and_writes_nothing(generated, act_checkpoint, tmp_path, overrides, fragment):
    root, _ = generated
    overrides = [f"evaluate.checkpoint={act_checkpoint}" if o == "CKPT" else o for o in overrides]
    scratch = tmp_path / "art"
    (scratch / TASK).mkdir(parents=True)
    (scratch / TASK / "generate_demos").symlink_to(ArtifactPaths(root, TASK).generate_demos.root)
    cfg = _cfg(scratch, *overrides)
    with pytest.raises(HoiforgeError) as err:
        evaluate(cfg, ArtifactPaths(scratch, cfg.task.name))
    msg = str(err.value)
    assert fragment in msg and "\n" not in msg, msg
    assert not list(scratch.rglob("evaluate")), "nothing written"


def test_other_task_runs_when_allowed(generated, act_checkpoint, tmp_path):
    cfg = load_config("task=box_lift", "profile=smoke", f"artifacts_root={tmp_path}", "evaluate.policy=act",
                      f"evaluate.checkpoint={act_checkpoint}", "evaluate.allow_other_task=true", "evaluate.episodes=1",
                      "evaluate.horizon_s=0.08", "evaluate.video.count=0")  # fmt: skip
    info = evaluate(cfg, ArtifactPaths(tmp_path, "box_lift"))
    assert info["task"] == "box_lift" and info["per_episode"][0]["steps"] == 2


def test_cli_bad_policy_exits_2(project):
    proc = run_in(project, sys.executable, "-m", "stages.evaluate", "profile=smoke", "evaluate.policy=nope")
    assert proc.returncode == 2, proc.stderr
    errors = [ln for ln in proc.stderr.splitlines() if ln.startswith("error: ")]
    assert len(errors) == 1 and "evaluate.policy: 'nope'" in errors[0], proc.stderr
    assert not (project / "artifacts").exists() or not list((project / "artifacts").rglob("eval_info.json"))
