"""How the harness executes a checkpoint policy's chunks: the policy's own receding horizon,
or ACT-style temporal ensembling (a chunk every step, each step's action the weighted mean of
the chunks that predicted it); grasp signals snapped to the demos' 0 / 1."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
import torch

from pipeline.errors import ConfigError
from pipeline.evaluate.policies import CheckpointPolicy
from tests.pipeline.evaluate.checkpoints import write_act_checkpoint

CHUNK = 4


@pytest.fixture(scope="module")
def checkpoint(tmp_path_factory):
    return write_act_checkpoint(tmp_path_factory.mktemp("act") / "pretrained_model", "box_lift", 1.0, CHUNK)


def _policy(path, mode, grasp=None, coeff=0.01, stand=None):
    execution = SimpleNamespace(mode=mode, ensemble_coeff=coeff, grasp_threshold=grasp, stand_threshold=stand)
    return CheckpointPolicy(path, "act", "cpu", 70, (64, 64), execution)


def _obs(k):
    rng = np.random.default_rng(k)
    return {"observation.state": rng.normal(size=70).astype(np.float32),
            "observation.images.ego": rng.integers(0, 255, (64, 64, 3), dtype=np.uint8), "task": "lift"}  # fmt: skip


def _chunk(policy, obs):
    return policy.inner.predict_chunk(policy_batch(policy, obs))[0].numpy()


def policy_batch(policy, obs):
    img = torch.from_numpy(obs["observation.images.ego"]).permute(2, 0, 1)[None].float() / 255.0
    return {"observation.state": torch.from_numpy(obs["observation.state"])[None],
            "observation.images.ego": img, "task": [obs["task"]]}  # fmt: skip


def test_receding_horizon_runs_the_policy_queue(checkpoint):
    p = _policy(checkpoint, "receding")
    p.reset(0, 0)
    first = _chunk(p, _obs(0))
    got = [p.select_action(_obs(k)) for k in range(CHUNK + 1)]
    np.testing.assert_allclose(np.stack(got[:CHUNK]), first, atol=1e-5)  # one chunk, from the first observation
    np.testing.assert_allclose(got[CHUNK], _chunk(p, _obs(CHUNK))[0], atol=1e-5)  # then a new one


def test_ensemble_averages_the_chunks_that_predicted_the_step(checkpoint):
    coeff = 0.5
    p = _policy(checkpoint, "ensemble", coeff=coeff)
    p.reset(0, 0)
    chunks = [_chunk(p, _obs(k)) for k in range(3)]
    got = [p.select_action(_obs(k)) for k in range(3)]
    w = np.exp(-coeff * np.arange(3))  # the oldest chunk weighs most
    np.testing.assert_allclose(got[0], chunks[0][0], atol=1e-5)
    np.testing.assert_allclose(got[1], (w[0] * chunks[0][1] + w[1] * chunks[1][0]) / w[:2].sum(), atol=1e-5)
    want = (w[0] * chunks[0][2] + w[1] * chunks[1][1] + w[2] * chunks[2][0]) / w.sum()
    np.testing.assert_allclose(got[2], want, atol=1e-5)
    p.reset(1, 1)  # a new episode forgets the old chunks
    np.testing.assert_allclose(p.select_action(_obs(5)), _chunk(p, _obs(5))[0], atol=1e-5)


def test_grasp_signals_are_snapped_to_the_demos_values(checkpoint):
    raw, snapped = _policy(checkpoint, "receding"), _policy(checkpoint, "receding", grasp=0.5)
    a = np.stack([raw.select_action(_obs(k)) for k in range(CHUNK)])
    b = np.stack([snapped.select_action(_obs(k)) for k in range(CHUNK)])
    assert not np.isin(a[:, 21:23], (0.0, 1.0)).all()  # the network's values (std 1 around 0)
    np.testing.assert_array_equal(b[:, 21:23], (a[:, 21:23] >= 0.5).astype(float))
    np.testing.assert_allclose(b[:, :21], a[:, :21], atol=1e-6)  # the rest as predicted
    assert snapped.describe()["execution"] == "receding" and snapped.describe()["grasp_threshold"] == 0.5


def test_small_walk_commands_stand(checkpoint):
    raw = _policy(checkpoint, "receding")
    a = np.stack([raw.select_action(_obs(k)) for k in range(CHUNK)])
    walk = np.abs(a[:, 17:20]).max(axis=1)
    th = float(np.median(walk))  # some steps below it, some above
    stand = _policy(checkpoint, "receding", stand=th)
    b = np.stack([stand.select_action(_obs(k)) for k in range(CHUNK)])
    below = walk < th
    assert below.any() and (~below).any()
    np.testing.assert_array_equal(b[below, 17:20], 0.0)
    np.testing.assert_allclose(b[~below], a[~below], atol=1e-6)  # a walk command is kept whole
    np.testing.assert_allclose(np.delete(b, np.s_[17:20], axis=1), np.delete(a, np.s_[17:20], axis=1), atol=1e-6)


def test_ensemble_refuses_a_policy_with_observation_history(checkpoint, monkeypatch):
    from pipeline.policy import runtime

    monkeypatch.setattr(runtime, "CHUNK_FROM_OBSERVATION", ("flow",))
    with pytest.raises(ConfigError, match=r"evaluate\.execution\.mode: ensemble needs a policy"):
        _policy(checkpoint, "ensemble")
