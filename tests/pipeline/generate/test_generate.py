"""Demo generation: determinism across workers, resume after SIGKILL, ablation switches,
failure reasons, and the dataset (LeRobot round trip)."""

from __future__ import annotations

import functools
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from pipeline.artifacts.mcap_episode import read_episode, read_episode_meta
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.generate.run import load_results, prepare_trials_dir, run_trials, trial_mcap
from stages import generate_demos
from tests.conftest import copy_project, load_config, run_in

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
    make = functools.partial(generate_demos.build_runner, cfg, str(paths.annotate_skills.skills),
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
    runner = generate_demos.build_runner(cfg, str(paths.annotate_skills.skills), str(paths.annotate_skills.episode))
    assert runner.checker is None


def test_resume_after_sigkill_keeps_every_episode_once(tmp_path):
    project = copy_project(tmp_path / "project")
    args = [sys.executable, "-m", "stages.{}", f"task={TASK}", "profile=smoke"]
    for stage in ("source_demo", "annotate_skills"):
        run_in(project, *[a.format(stage) for a in args], check=True)
    gen = [a.format("generate_demos") for a in args] + [
        "generate_demos.num_demos=3",
        "generate_demos.max_trials=6",
    ]
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    trials = project / "artifacts" / TASK / "generate_demos" / "trials"
    proc = subprocess.Popen(gen, cwd=project, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 240
    while time.time() < deadline and len(list(trials.glob("trial_*.json"))) < 1:
        time.sleep(0.2)
    time.sleep(0.5)  # in the middle of the next trial
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = {p.name for p in trials.glob("trial_*.json")}
    assert before, "no trial finished before the kill"
    run_in(project, *gen, check=True)
    results = load_results(trials)
    accepted = sorted(i for i, r in results.items() if r.accepted)
    stats = json.loads((project / "artifacts" / TASK / "generate_demos" / "stats.json").read_text())
    assert (
        stats["accepted"]
        == 3
        == len(list((project / "artifacts" / TASK / "generate_demos" / "episodes").glob("*.mcap")))
    )
    assert len(accepted) >= 3 and before <= {p.name for p in trials.glob("trial_*.json")}
    assert not list(trials.glob(".*tmp*")), "no temp files survive"
    from pipeline.artifacts.lerobot_io import open_lerobot_dataset

    ds = open_lerobot_dataset(project / "artifacts" / TASK / "generate_demos" / "lerobot")
    assert ds.meta.total_episodes == 3
    assert ds[0]["action"].shape[0] == 23 and ds[0]["observation.images.ego"].shape[0] == 3


@pytest.fixture(scope="module")
def generated(annotated):
    """Two accepted demos generated by the stage into the scratch artifacts root."""
    cfg = load_config(f"task={TASK}", "profile=smoke", "generate_demos.num_demos=2")
    paths = ArtifactPaths(annotated, TASK)
    generate_demos.run(cfg, paths)
    return paths.generate_demos


def test_lerobot_act_loss_falls_on_a_generated_dataset(generated):
    """LeRobot's own ACT (ResNet backbone from scratch, no download) trains on the dataset."""
    import torch
    from lerobot.configs.types import FeatureType
    from lerobot.datasets.utils import dataset_to_policy_features
    from lerobot.policies.act.configuration_act import ACTConfig
    from lerobot.policies.act.modeling_act import ACTPolicy
    from lerobot.policies.act.processor_act import make_act_pre_post_processors

    from pipeline.artifacts.lerobot_io import open_lerobot_dataset

    ds = open_lerobot_dataset(generated.dataset)
    feats = dataset_to_policy_features(ds.meta.features)
    outputs = {k: f for k, f in feats.items() if f.type is FeatureType.ACTION}
    inputs = {k: f for k, f in feats.items() if k not in outputs}
    assert set(inputs) == {"observation.state", "observation.images.ego"} and set(outputs) == {"action"}
    chunk = 10
    cfg = ACTConfig(input_features=inputs, output_features=outputs, chunk_size=chunk, n_action_steps=chunk,
                    pretrained_backbone_weights=None, dim_model=64, n_heads=2, dim_feedforward=128,
                    n_encoder_layers=1, n_decoder_layers=1, latent_dim=8, n_vae_encoder_layers=1,
                    device="cpu")  # fmt: skip
    torch.manual_seed(0)
    policy = ACTPolicy(cfg)
    pre, _ = make_act_pre_post_processors(cfg, dataset_stats=ds.meta.stats)
    fps = ds.meta.fps
    ds = open_lerobot_dataset(generated.dataset, delta_timestamps={"action": [i / fps for i in range(chunk)]})
    loader = torch.utils.data.DataLoader(ds, batch_size=4, shuffle=True, generator=torch.Generator().manual_seed(0))
    opt = torch.optim.AdamW(policy.parameters(), lr=1e-3)
    losses, batches = [], iter(loader)
    for _ in range(20):
        batch = next(batches, None)
        if batch is None:
            batches = iter(loader)
            batch = next(batches)
        loss, _ = policy.forward(pre(batch))
        opt.zero_grad()
        loss.backward()
        opt.step()
        losses.append(loss.item())
    assert all(np.isfinite(losses))
    assert np.mean(losses[-5:]) < 0.6 * np.mean(losses[:5]), losses


def test_shards_run_as_separate_jobs_then_merge(annotated, tmp_path):
    """Shard jobs only add trial files; the merge (a plain run) writes the one dataset."""
    import shutil

    from stages.runner import _split_run

    assert _split_run(["-m", "generate_demos.shard=0,1", "generate_demos.num_shards=2", "task=box_lift"])
    assert not _split_run(["-m", "task=box_lift,push_button", "generate_demos.shard=0,1"])
    assert not _split_run(["generate_demos.shard=1", "generate_demos.num_shards=2"])
    for part in ("source", "annotate_skills"):
        shutil.copytree(annotated / TASK / part, tmp_path / TASK / part)
    paths = ArtifactPaths(tmp_path, TASK)
    common = (f"task={TASK}", "profile=smoke", "generate_demos.num_demos=1", "generate_demos.max_trials=2")
    for shard in (0, 1):
        cfg = load_config(*common, "generate_demos.num_shards=2", f"generate_demos.shard={shard}")
        generate_demos.run(cfg, paths)
        assert not paths.generate_demos.stats.exists(), "a shard writes no dataset"
    shard_runs = load_results(paths.generate_demos.trials)
    assert sorted(shard_runs) == [0, 1]
    generate_demos.run(load_config(*common), paths)
    stats = json.loads(paths.generate_demos.stats.read_text())
    assert stats["accepted"] == 1 and load_results(paths.generate_demos.trials).keys() == shard_runs.keys()


def test_episodes_carry_body_transforms_from_their_states(generated, scenes):
    """Trials record states only; the rendered episode has /tf, the bodies' forward kinematics
    of its recorded qpos (what Foxglove shows and the HOI model reads)."""
    import mujoco

    from pipeline.artifacts.mcap_episode import read_episode
    from pipeline.generate.run import trial_mcap

    episode = read_episode(sorted(generated.episodes.glob("*.mcap"))[0])
    tf, qpos = episode.transforms, episode.streams["/state/qpos"]
    assert tf is not None and np.array_equal(tf.t, qpos.t)
    model = scenes(TASK)[1].model
    data = mujoco.MjData(model)
    k = len(tf.t) // 2
    data.qpos[:] = qpos.data[k]
    mujoco.mj_kinematics(model, data)
    for name in ("pelvis", "right_wrist_yaw_link"):
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
        assert np.allclose(tf.pos[k, tf.names.index(name)], data.xpos[body])
    assert read_episode(trial_mcap(generated.trials, int(episode.meta.extra["trial"]))).transforms is None
    # for Foxglove: the ego camera's frame in /tf, its calibration, the joints by name
    cam = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, "ego")
    assert "ego" in tf.names and episode.images["ego"].fovy_deg == float(model.cam_fovy[cam])
    mujoco.mj_forward(model, data)
    assert np.allclose(tf.pos[k, tf.names.index("ego")], data.cam_xpos[cam])
    with open(sorted(generated.episodes.glob("*.mcap"))[0], "rb") as f:
        from mcap.reader import make_reader

        stats = make_reader(f).get_summary().statistics.channel_message_counts
        counts = {c.topic: stats[i] for i, c in make_reader(f).get_summary().channels.items()}
    assert counts["/joint_states"] == len(qpos.t)
    assert counts["/camera/ego/calibration"] == len(episode.images["ego"].t)
    # what made it: the trial's generation settings and the rendering's
    assert episode.meta.config["render"]["cameras"] == ["ego"]
    assert "motion_noise" in episode.meta.config["generate_demos"]


def test_a_solver_that_raises_rejects_only_its_trial(annotated, tmp_path, monkeypatch):
    """placo raising inside a trial (a planner's spline, seen once in 20 trials) is that trial's
    failure, "error" with the message, not the end of the run: the same seed would raise again."""
    cfg = load_config(f"task={TASK}", "profile=smoke")
    paths = ArtifactPaths(annotated, TASK)
    runner = generate_demos.build_runner(cfg, str(paths.annotate_skills.skills), str(paths.annotate_skills.episode))

    def boom(*args, **kwargs):
        raise RuntimeError("Trying to add a point in a cublic spline before a previous one")

    monkeypatch.setattr(runner.controller, "walk_to", boom)
    result = runner.run(0, tmp_path / "trial.mcap")
    assert not result.accepted and result.reason == "error"
    assert "cublic spline" in result.detail
    monkeypatch.undo()
    assert runner.run(1, tmp_path / "next.mcap").reason != "error"
