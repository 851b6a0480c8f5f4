"""The open-loop check scores a policy's chunks against the recorded actions: zero for a
policy that predicts them exactly, the right units and stand-phase count otherwise."""

import numpy as np
import pytest
import torch

from pipeline.policy.data import load_policy_data
from pipeline.policy.open_loop import open_loop


class Oracle:
    """Predicts the recorded chunk of the frame whose state it is shown (plus ``offset``)."""

    def __init__(self, data, offset=None, chunk=16):
        self.data, self.offset, self.chunk, self.calls = data, offset, chunk, []

    def predict_chunk(self, batch):
        k = int(np.flatnonzero((self.data.state == batch["observation.state"][0].numpy()).all(axis=1))[0])
        self.calls.append(k)
        end = self.data.ends[self.data.episode[k]]
        a = self.data.action[np.minimum(np.arange(k, k + self.chunk), end - 1)].astype(np.float32)
        if self.offset is not None:
            a = a + self.offset
        return torch.from_numpy(a)[None]


@pytest.fixture
def data(tiny_dataset, tmp_path):
    d = load_policy_data(tiny_dataset, ["ego"], tmp_path / "cache", 70, 23)
    d.action = d.action.copy()
    d.action[:, 17:20] = 0.0  # the demonstration stands: walk command zero everywhere
    d.action[:, 21:23] = (d.action[:, 21:23] > 0).astype(np.float32)  # grasp signals 0 / 1
    return d


def test_a_policy_that_predicts_the_demo_scores_zero(data):
    oracle = Oracle(data)
    r = open_loop(oracle, data, [1, 2], "ego", 8, [0.01, 0.01, 0.02])
    n = int(data.ends[1] - data.starts[1])
    assert r.chunks == 2 * -(-n // 8) and oracle.calls[:2] == [int(data.starts[1]), int(data.starts[1]) + 8]
    assert r.upper_body_mae == 0 and r.command_mae == [0, 0, 0] and r.pelvis_height_mae == 0 and r.grasp_error == 0
    assert r.stand_frames == 2 * n and r.stand_walk_fraction == 0 and r.stand_command == 0
    assert open_loop(oracle, data, [1], "ego", 8).stand_walk_fraction is None  # no threshold given


def test_errors_in_the_units_of_each_part(data):
    offset = np.zeros(23, np.float32)
    offset[:17], offset[18], offset[20] = 0.1, 0.05, -0.02  # rad, vy m/s (above the deadband), m
    offset[21:23] = np.where(data.action[0, 21:23] > 0.5, -0.6, 0.6)  # flips frame 0's grasp signals
    r = open_loop(Oracle(data, offset), data, [0], "ego", 4, [0.01, 0.01, 0.02])
    assert r.upper_body_mae == pytest.approx(0.1, abs=1e-5)
    assert r.command_mae == pytest.approx([0.0, 0.05, 0.0], abs=1e-6)
    assert r.pelvis_height_mae == pytest.approx(0.02, abs=1e-6)
    assert 0 < r.grasp_error <= 1 and r.stand_walk_fraction == 1.0 and r.stand_command == pytest.approx(0.05)


def test_no_frames_is_an_error(data):
    with pytest.raises(ValueError, match="no frames"):
        open_loop(Oracle(data), data, [], "ego", 8, [0.01, 0.01, 0.02])
