"""A deferred recorder writes the same streams as one that encodes every sample as it comes."""

from __future__ import annotations

import numpy as np

from pipeline.artifacts.mcap_episode import EpisodeWriter, read_episode
from pipeline.sim.env import SimEnv
from pipeline.sim.recorder import ACTION, QPOS, RateRecorder, episode_meta


def _record(env: SimEnv, path, defer: bool, flush: bool = True) -> None:
    env.reset(0)
    rng = np.random.default_rng(0)
    with EpisodeWriter(path, episode_meta(env, {}, 0)) as writer:
        rec = RateRecorder(writer, env, lambda: np.arange(23, dtype=float) + env.time, transforms=False,
                           defer=defer)  # fmt: skip
        rec(env)
        for _ in range(60):  # a few state and action periods, the arms moving
            env.data.ctrl[:] = rng.normal(0.0, 5.0, env.model.nu)
            env.step(n=4)
            rec(env)
        if flush:
            rec.flush()
        rec.write_transforms()


def test_deferred_streams_equal_immediate(scenes, tmp_path):
    _, scene = scenes("box_lift")
    env = SimEnv(scene)
    _record(env, tmp_path / "now.mcap", defer=False)
    _record(env, tmp_path / "later.mcap", defer=True)
    now, later = read_episode(tmp_path / "now.mcap"), read_episode(tmp_path / "later.mcap")
    assert set(now.streams) == set(later.streams) and {QPOS, ACTION} <= set(now.streams)
    for topic, stream in now.streams.items():
        np.testing.assert_array_equal(stream.t, later.streams[topic].t)
        np.testing.assert_array_equal(stream.data, later.streams[topic].data)
        assert stream.names == later.streams[topic].names
    assert len(now.streams[QPOS].t) > 5
    np.testing.assert_array_equal(now.transforms.pos, later.transforms.pos)


def test_deferred_without_flush_writes_no_streams(scenes, tmp_path):
    _, scene = scenes("box_lift")
    _record(SimEnv(scene), tmp_path / "dropped.mcap", defer=True, flush=False)
    assert not read_episode(tmp_path / "dropped.mcap").streams
