"""Reading a LeRobot dataset for training: decoded-frame cache, delta-index windows, bad input."""

import numpy as np
import pytest

from pipeline.artifacts.errors import ArtifactError
from pipeline.policy.data import BatchSampler, load_policy_data
from tests.pipeline.policy.policy_data import EPISODES, SIZE, T, write_dataset


def test_cache_holds_the_decoded_video_and_is_reused(tiny_dataset, tmp_path):
    data = load_policy_data(tiny_dataset, ["ego"], tmp_path / "cache", 70, 23)
    frames = data.images["observation.images.ego"]
    assert frames.shape == (EPISODES * T, SIZE, SIZE, 3) and frames.dtype == np.uint8
    assert list(data.starts) == [0, T, 2 * T] and data.task[0] != data.task[1]
    # The moving square: bright orange pixels on the left early in an episode, right later.
    red = frames[..., 0].astype(float)
    assert red[0, 10:20, 4:12].mean() > red[0, 10:20, 24:32].mean() + 80
    assert red[T - 1, 10:20, 24:32].mean() > red[T - 1, 10:20, 4:12].mean() + 80
    cached = sorted((tmp_path / "cache").rglob("*.npy"))
    assert len(cached) == 1
    mtime = cached[0].stat().st_mtime_ns
    again = load_policy_data(tiny_dataset, ["ego"], tmp_path / "cache", 70, 23)
    assert cached[0].stat().st_mtime_ns == mtime
    np.testing.assert_array_equal(again.images["observation.images.ego"], frames)


def test_windows_pad_at_episode_bounds(tiny_dataset, tmp_path):
    data = load_policy_data(tiny_dataset, ["ego"], tmp_path / "cache", 70, 23)
    s = BatchSampler(data, data.frames_of([0, 1, 2]), [-1, 0], list(range(-1, 15)))
    b = s.batch_at(np.array([0, T - 3]))  # the first frame and one near the end of episode 0
    assert b["observation.state"].shape == (2, 2, 70) and b["observation.images.ego"].shape == (2, 2, 3, SIZE, SIZE)
    assert b["observation.state_is_pad"][0].tolist() == [True, False]
    assert b["action"].shape == (2, 16, 23)
    pad = b["action_is_pad"][1].numpy()
    assert not pad[:4].any() and pad[4:].all()  # frames T-4 .. T-1 exist, the rest is past the end
    np.testing.assert_array_equal(b["action"][1, 4:].numpy(), np.repeat(data.action[T - 1][None], 12, 0))
    assert float(b["observation.images.ego"].max()) <= 1.0


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [({"action_dim": 20}, "'action' has shape (20,)"), ({"camera": "head"}, "no 'ego' camera")],
)
def test_bad_datasets_are_one_line_errors(tmp_path, kwargs, message):
    root = write_dataset(tmp_path / "ds", episodes=1, **kwargs)
    with pytest.raises(ArtifactError, match=message.replace("(", r"\(").replace(")", r"\)")):
        load_policy_data(root, ["ego"], tmp_path / "cache", 70, 23)
    assert not (tmp_path / "cache").exists()


def test_missing_dataset(tmp_path):
    with pytest.raises(ArtifactError, match="missing input artifact"):
        load_policy_data(tmp_path / "nope", ["ego"], tmp_path / "cache", 70, 23)
