"""train_dit end to end on smoke scene_check episodes of two tasks (the selected task's plus an
extra source: one model across tasks), in a scratch artifacts root."""

import json
import os
import subprocess
import sys

from pipeline.artifacts.mcap_episode import read_episode
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.paths import PROJECT_ROOT


def _run(*args: str, root) -> None:
    env = {**os.environ, "MUJOCO_GL": "egl", "HF_HUB_OFFLINE": "1", "OMP_NUM_THREADS": "1"}
    cmd = [sys.executable, "-m", *args, "profile=smoke", f"artifacts_root={root}"]
    proc = subprocess.run(cmd, cwd=PROJECT_ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]


def test_train_dit_smoke_end_to_end(tmp_path):
    root = tmp_path / "artifacts"
    _run("stages.scene_check", "task=box_lift", root=root)
    _run("stages.scene_check", "task=push_button", root=root)
    multitask = (
        "train_dit.source_stage=scene_check",
        "train_dit.group=multitask",
        "train_dit.extra_sources=[{task: push_button, stage: scene_check}]",
    )
    _run("stages.train_dit", *multitask, root=root)
    out = ArtifactPaths(root, "multitask").train_dit
    assert out.checkpoint.is_file()
    assert (out.live / "plots" / "metrics" / "train" / "loss.tsv").is_file()
    summary = json.loads(out.metrics.read_text())
    assert summary["train"]["steps"] == 40 and set(summary["tasks"]) == {"box_lift", "push_button"}
    assert summary["data"]["sources"] == ["box_lift/scene_check", "push_button/scene_check"]
    for task in ("box_lift", "push_button"):
        metrics = json.loads(out.task_metrics(task).read_text())
        assert {"model", "nearest_neighbour", "mean_trajectory", "ground_truth"} <= set(metrics)
        # One standing episode per task, held out and trained on: the nearest-neighbour baseline
        # retrieves it exactly, and the model (started from it, re-running 5 % of the DDIM
        # trajectory) stays within centimetres of it.
        assert metrics["held_out_is_train"] and metrics["nearest_neighbour"]["mpjpe_mm"] < 1.0
        # The sampler's start scored alone: the same episode, aligned to its own conditions.
        assert metrics["retrieved_init"]["mpjpe_mm"] < 1.0
        assert 0.0 < metrics["model"]["mpjpe_mm"] < 50.0
        episode = read_episode(out.sample(task, 0))
        assert episode.meta.kinematic and "/hoi/contacts" in episode.streams
    # A second run with more steps resumes from the checkpoint.
    _run("stages.train_dit", *multitask, "train_dit.train.steps=50", root=root)
    assert json.loads(out.metrics.read_text())["train"]["resumed_from"] == 40
