"""train_policy end to end on a small real LeRobot dataset: all four policy types through
LeRobot's factory, the LeRobot output layout, resume after SIGKILL, bad input."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest
import torch
from safetensors.torch import load_file

from pipeline.artifacts.paths import ArtifactPaths
from pipeline.errors import HoiforgeError
from pipeline.paths import PROJECT_ROOT
from pipeline.policy.runtime import load_policy
from stages.train_policy import run
from tests.conftest import load_config
from tests.pipeline.policy.policy_data import write_dataset

ENV = {**os.environ, "MUJOCO_GL": "egl", "HF_HUB_OFFLINE": "1", "OMP_NUM_THREADS": "1"}


def _cmd(root, *overrides):
    return [sys.executable, "-m", "stages.train_policy", "task=box_lift", "profile=smoke", f"artifacts_root={root}",
            "train_policy.policy=flow", *overrides]  # fmt: skip


def _run_in_process(root, *overrides):
    cfg = load_config("task=box_lift", "profile=smoke", f"artifacts_root={root}", *overrides)
    run(cfg, ArtifactPaths.from_config(cfg.artifacts_root, cfg.task.name))
    return ArtifactPaths(root, "box_lift").train_policy


def _obs(batch=1):
    return {"observation.state": torch.zeros(batch, 70), "observation.images.ego": torch.rand(batch, 3, 32, 32),
            "task": ["Lift up the box."] * batch}  # fmt: skip


@pytest.mark.slow
def test_resume_after_sigkill_matches_an_uninterrupted_run(tmp_path, tiny_dataset):
    import shutil

    long_run = ("train_policy.train.steps=150", "train_policy.train.checkpoint_every=10")
    roots = {}
    for name in ("straight", "killed"):
        roots[name] = tmp_path / name
        shutil.copytree(tiny_dataset, roots[name] / "box_lift" / "generate_demos" / "lerobot")
    proc = subprocess.run(_cmd(roots["straight"], *long_run), cwd=PROJECT_ROOT, env=ENV, capture_output=True,
                          text=True, timeout=600)  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = ArtifactPaths(roots["killed"], "box_lift").train_policy.policy("flow")
    victim = subprocess.Popen(_cmd(roots["killed"], *long_run), cwd=PROJECT_ROOT, env=ENV,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
    deadline = time.monotonic() + 300
    while not out.training_state.exists() and victim.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
    victim.send_signal(signal.SIGKILL)
    assert victim.wait() == -signal.SIGKILL, "the run ended before it could be killed"
    step = torch.load(out.training_state, weights_only=False)["step"]
    assert 0 < step < 150
    assert not out.pretrained_model.exists()  # nothing half-written
    proc = subprocess.run(_cmd(roots["killed"], *long_run), cwd=PROJECT_ROOT, env=ENV, capture_output=True,
                          text=True, timeout=600)  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    metrics = json.loads(out.metrics.read_text())
    assert metrics["train"]["resumed_from"] >= step and metrics["train"]["steps"] == 150
    straight = ArtifactPaths(roots["straight"], "box_lift").train_policy.policy("flow")
    a = load_file(straight.pretrained_model / "model.safetensors")
    b = load_file(out.pretrained_model / "model.safetensors")
    assert a.keys() == b.keys()
    for k in a:
        assert torch.equal(a[k], b[k]), k


@pytest.mark.slow
@pytest.mark.parametrize("choice", ["flow", "groot", "act", "diffusion"])
def test_every_policy_type_trains_into_lerobot_layout(artifacts_with_dataset, choice):
    tp = _run_in_process(artifacts_with_dataset, f"train_policy.policy={choice}", "train_policy.train.steps=4",
                         "train_policy.val_episodes=1", "train_policy.train.val_batches=1")  # fmt: skip
    out = tp.policy(choice)
    for folder in (out.pretrained_model, out.best_model):
        for name in ("config.json", "model.safetensors", "policy_preprocessor.json", "policy_postprocessor.json"):
            assert (folder / name).is_file(), folder / name
    config = json.loads((out.pretrained_model / "config.json").read_text())
    assert config["type"] == {"groot": "hoi_groot"}.get(choice, choice)
    assert config["normalization_mapping"] == {"VISUAL": "MEAN_STD", "STATE": "MIN_MAX", "ACTION": "MIN_MAX"}
    if choice in ("act", "diffusion"):
        assert config["pretrained_backbone_weights"] is None
    metrics = json.loads(out.metrics.read_text())
    assert metrics["train"]["steps"] == 4 and metrics["data"]["episodes"] == {"train": 2, "held_out": 1}
    assert metrics["train"]["best_val_loss"] is not None
    check = metrics["open_loop"]  # the held-out episode, open loop (not for diffusion's observation history)
    assert (check is None) == (choice == "diffusion")
    if check is not None:
        assert check["episodes"] == [2] and check["chunks"] > 0 and check["upper_body_mae"] > 0
    assert (out.live / "plots" / "metrics" / "train" / "loss.tsv").is_file()
    policy = load_policy(out.pretrained_model)
    policy.reset()
    assert policy.select_action(_obs(2)).shape == (2, 23)


def test_unknown_policy_is_a_one_line_error(artifacts_with_dataset):
    with pytest.raises(HoiforgeError, match=r"train_policy.policy: 'pi0' is not one of"):
        _run_in_process(artifacts_with_dataset, "train_policy.policy=pi0")


def test_unknown_policy_field_is_a_one_line_error(artifacts_with_dataset):
    with pytest.raises(HoiforgeError, match=r"train_policy.policies.flow: unknown field\(s\) \['dim_modle'\]"):
        _run_in_process(artifacts_with_dataset, "+train_policy.policies.flow.dim_modle=3")


def test_dataset_without_the_camera_leaves_nothing(tmp_path):
    root = tmp_path / "artifacts"
    write_dataset(root / "box_lift" / "generate_demos" / "lerobot", camera="head", episodes=1)
    with pytest.raises(HoiforgeError, match="no 'ego' camera"):
        _run_in_process(root)
    assert not (root / "box_lift" / "train_policy" / "flow").exists()


def test_resume_from_another_config_is_refused(artifacts_with_dataset):
    tp = _run_in_process(artifacts_with_dataset, "train_policy.train.steps=2")
    before = (tp.policy("flow").pretrained_model / "model.safetensors").read_bytes()
    with pytest.raises(HoiforgeError, match=r"training_state.pt: training state of another config"):
        _run_in_process(artifacts_with_dataset, "train_policy.train.steps=2", "train_policy.policies.flow.dim_model=48")
    assert (tp.policy("flow").pretrained_model / "model.safetensors").read_bytes() == before


def test_exit_code_2_from_the_command_line(artifacts_with_dataset):
    proc = subprocess.run(_cmd(artifacts_with_dataset, "train_policy.source_stage=scene_check"), cwd=PROJECT_ROOT,
                          env=ENV, capture_output=True, text=True, timeout=300)  # fmt: skip
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines()[-1].startswith("error: ")
