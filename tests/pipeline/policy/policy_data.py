"""A small real LeRobot v3 dataset in the project's layout (70-D state, 23-D hybrid action,
32x32 ego video) whose actions depend on the image and the state, for the policy tests."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from pipeline.artifacts.lerobot_io import LeRobotWriter, features_for

EPISODES, T, SIZE = 3, 30, 32
PROMPTS = ["Lift the box from the table.", "Lift up the box."]


def write_dataset(root: Path, *, action_dim: int = 23, camera: str = "ego", episodes: int = EPISODES) -> Path:
    rng = np.random.default_rng(0)
    feats = features_for([f"s{i}" for i in range(70)], [f"a{i}" for i in range(action_dim)], {camera: (SIZE, SIZE)})
    with LeRobotWriter(root, "local/policy_test", 25, feats) as w:
        for e in range(episodes):
            phase = np.linspace(0, 1, T)
            state = np.zeros((T, 70), np.float32)
            state[:, :23] = np.sin(phase[:, None] * 3 + np.arange(23) * 0.3 + e)
            action = np.zeros((T, action_dim), np.float32)
            action[:, : min(23, action_dim)] = np.roll(state[:, :23], -2, axis=0)[:, : min(23, action_dim)]
            images = np.zeros((T, SIZE, SIZE, 3), np.uint8)
            for t in range(T):  # a bright square that moves with the phase
                x = int(4 + 20 * phase[t])
                images[t, 10:20, x : x + 8] = (200, 120, 40)
            images += rng.integers(0, 20, images.shape, dtype=np.uint8)
            w.add_episode({"observation.state": state, "action": action, f"observation.images.{camera}": images},
                          task=PROMPTS[e % 2])  # fmt: skip
    return root


@pytest.fixture(scope="session")
def tiny_dataset(tmp_path_factory) -> Path:
    return write_dataset(tmp_path_factory.mktemp("policy_ds") / "lerobot")


@pytest.fixture
def artifacts_with_dataset(tmp_path, tiny_dataset) -> Path:
    """An artifacts root whose box_lift generate_demos dataset is ``tiny_dataset``."""
    root = tmp_path / "artifacts"
    shutil.copytree(tiny_dataset, root / "box_lift" / "generate_demos" / "lerobot")
    return root
