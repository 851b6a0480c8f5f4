"""Reference validation: one-line errors naming the file."""

from __future__ import annotations

import numpy as np
import pytest

from pipeline.artifacts.episode import Stream
from pipeline.artifacts.errors import ArtifactError
from pipeline.artifacts.mcap_episode import read_episode, write_episode
from pipeline.artifacts.paths import ArtifactPaths
from pipeline.tracker.library import min_frames
from pipeline.tracker.references import QPOS, load_clip


@pytest.fixture(scope="module")
def source(reference_root):
    return ArtifactPaths(reference_root, "box_lift").scene_check.episode(0)


def _variant(tmp_path, source, name, edit):
    episode = read_episode(source, images=False)
    qs = episode.streams[QPOS]
    names, data = edit(list(qs.names), qs.data.copy())
    episode.streams = {QPOS: Stream(qs.t[: len(data)], data, names)}
    return write_episode(tmp_path / name, episode)


def _load(path, library, cfg):
    return load_clip(path, library.kin, library.dt, min_frames(cfg.train_tracker), True)


def test_clip_from_a_simulated_episode(source, library, tracker_cfg):
    clip = _load(source, library, tracker_cfg)
    assert clip.torque is not None and clip.torque.shape == (len(clip), 29)
    assert len(clip) == 51 and clip.dt == pytest.approx(0.02)
    # standing beside the table: both feet on the floor, no hand on the box
    assert np.all(clip.contacts[:, 2:] == 1) and np.all(clip.contacts[:, :2] == 0)


@pytest.mark.parametrize(
    ("case", "edit", "message"),
    [
        ("short", lambda n, d: (n, d[:5]), "shorter than the observation horizon"),
        ("robot", lambda n, d: ([c.replace("left_knee_joint", "left_knee") for c in n], d), "another robot model"),
        ("object", lambda n, d: (n[:36], d[:, :36]), "no object pose"),
    ],
)
def test_bad_reference_is_one_line_naming_the_file(tmp_path, source, library, tracker_cfg, case, edit, message):
    path = _variant(tmp_path, source, f"{case}.mcap", edit)
    with pytest.raises(ArtifactError) as err:
        _load(path, library, tracker_cfg)
    text = str(err.value)
    assert message in text and f"{case}.mcap" in text and "\n" not in text


def test_nan_in_a_reference(monkeypatch, source, library, tracker_cfg):
    """The episode writer refuses NaN; another tool's file (JSON null) reads as NaN."""
    from pipeline.tracker import references

    real = references.read_streams

    def with_nan(path, topics):
        meta, streams = real(path, topics)
        streams[QPOS].data[3, 9] = np.nan
        return meta, streams

    monkeypatch.setattr(references, "read_streams", with_nan)
    with pytest.raises(ArtifactError, match=r"episode_000000.mcap.*NaN.*sample 3"):
        _load(source, library, tracker_cfg)


def test_kinematic_clip_without_velocities_or_torques(tmp_path, source, library, tracker_cfg):
    """A DiT sample or import records qpos only: velocities by finite differences, the grasp
    from the hand contact labels, no distillation labels."""
    path = _variant(tmp_path, source, "kinematic.mcap", lambda n, d: (n, d))
    clip = _load(path, library, tracker_cfg)
    sim = _load(source, library, tracker_cfg)
    assert clip.torque is None
    np.testing.assert_array_equal(clip.grasp, clip.contacts[:, :2])
    np.testing.assert_allclose(clip.qpos, sim.qpos)
    # the standing robot barely moves: finite-difference velocities stay close to the recorded ones
    assert np.max(np.abs(clip.qvel - sim.qvel)) < 0.5
