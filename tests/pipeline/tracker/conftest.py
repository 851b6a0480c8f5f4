"""Reference clips for the tracker's tests: a scene_check episode of box_lift (the G1 standing
in physics under joint PD beside the table and its box: qpos, qvel and torques recorded)."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from pipeline.artifacts.paths import ArtifactPaths
from pipeline.paths import PROJECT_ROOT
from tests.conftest import load_config


@pytest.fixture(scope="session")
def reference_root(tmp_path_factory):
    root = tmp_path_factory.mktemp("tracker") / "artifacts"
    env = {**os.environ, "MUJOCO_GL": "egl", "HF_HUB_OFFLINE": "1", "OMP_NUM_THREADS": "1"}
    cmd = [sys.executable, "-m", "stages.scene_check", "task=box_lift", "profile=smoke", f"artifacts_root={root}"]
    proc = subprocess.run(cmd, cwd=PROJECT_ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return root


@pytest.fixture(scope="session")
def tracker_cfg():
    return load_config("task=box_lift", "profile=smoke", "train_tracker.references.source_stage=scene_check")


@pytest.fixture(scope="session")
def library(reference_root, tracker_cfg):
    from pipeline.tracker.library import build_library

    episodes = ArtifactPaths(reference_root, "box_lift").scene_check.episodes
    return build_library(tracker_cfg, episodes)
