"""train_tracker end to end (smoke) on a scene_check episode, in a scratch artifacts root:
distillation, PPO, evaluation, tracked MCAP with its reference; bad input exits 2 in one line."""

import json
import os
import subprocess
import sys

from pipeline.artifacts.mcap_episode import read_episode
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.paths import PROJECT_ROOT


def _run(*args: str, root) -> subprocess.CompletedProcess:
    env = {**os.environ, "MUJOCO_GL": "egl", "HF_HUB_OFFLINE": "1", "OMP_NUM_THREADS": "1"}
    cmd = [sys.executable, "-m", *args, "profile=smoke", f"artifacts_root={root}"]
    return subprocess.run(cmd, cwd=PROJECT_ROOT, env=env, capture_output=True, text=True, timeout=300)


def test_train_tracker_smoke_end_to_end(tmp_path):
    root = tmp_path / "artifacts"
    assert _run("stages.scene_check", "task=box_lift", root=root).returncode == 0
    src = "train_tracker.references.source_stage=scene_check"
    proc = _run("stages.train_tracker", src, root=root)
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = ArtifactPaths(root, "box_lift").train_tracker
    summary = json.loads(out.metrics.read_text())
    assert summary["ppo"]["iterations"] == 2 and summary["distill"]["samples"] == 50
    held = summary["sets"]["held_out"]
    assert held["clips"] == 1 and 0.0 <= held["success_rate"] <= 1.0 and held["mpkpe_mm"] > 0
    assert summary["held_out_after_distill"]["clips"] == 1
    assert (out.live / "plots" / "metrics" / "ppo" / "reward.tsv").is_file()
    episode = read_episode(next(out.episodes.glob("held_out_*.mcap")), images=False)
    names = episode.transforms.names
    assert "pelvis" in names and "reference/pelvis" in names
    assert "/reference/qpos" in episode.streams and episode.meta.extra["stage"] == "train_tracker"
    # more iterations resume from the checkpoint
    proc = _run("stages.train_tracker", src, "train_tracker.ppo.iterations=3", root=root)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert json.loads(out.metrics.read_text())["resumed_from"] == 2


def test_train_tracker_without_references_is_one_line(tmp_path):
    proc = _run("stages.train_tracker", root=tmp_path / "artifacts")
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "episodes" in lines[0], proc.stderr
