"""Retrieval-initialised sampling (``train_dit.sampling.init: retrieval``): retrieval by the
query's conditioning only, the SDEdit start of the sampler, and the masked condition."""

import math

import numpy as np
import pytest
import torch
from hoi_synth import piecewise_linear, tiny_generator

from pipeline.hoi.dit.configuration_dit import SamplingConfig
from pipeline.hoi.query import query_from_keys
from pipeline.hoi.representation import PlanarFrame, to_canonical, to_global
from pipeline.hoi.retrieval import conditioning, key_clock, query_conditioning, resample_keys, retrieved_keys

torch.set_num_threads(1)


def _moved(seq, frame: PlanarFrame):
    return to_global(to_canonical(seq, PlanarFrame.of_root(seq, 0)), frame)


def test_query_conditioning_is_the_baselines_conditioning_on_the_key_clock():
    _, _, keys = tiny_generator([piecewise_linear([10, 25, 40], n=81, seed=2)])
    query = query_from_keys(keys[0], "toy", "lift the box", 3)
    u, q = query_conditioning(query)
    assert len(u) == len(query.waypoints) > 0
    ref = conditioning(key_clock(keys[0]), u)
    for k in ref:
        np.testing.assert_allclose(q[k], ref[k], atol=1e-12)


def test_retrieval_picks_by_conditioning_re_anchors_and_keeps_the_key_count():
    _, _, train = tiny_generator([piecewise_linear([10, 25, 40], n=81, seed=s) for s in range(4)])
    truth = _moved(train[2], PlanarFrame(3.0, -1.0, 0.7))
    query = query_from_keys(truth, "toy", "lift the box", 3)
    got = retrieved_keys(train, query)
    assert got.source_keys == len(train[2])
    out = got.keys
    np.testing.assert_allclose(out.t - out.t[0], truth.t - truth.t[0], atol=1e-12)
    np.testing.assert_allclose(out.keypoints, truth.keypoints, atol=1e-9)
    np.testing.assert_allclose(out.obj_pos, truth.obj_pos, atol=1e-9)
    assert len(resample_keys(train[0], 2 * len(train[0]))) == 2 * len(train[0])


def test_key_count_weight_prefers_a_sequence_of_the_querys_length():
    _, _, train = tiny_generator([piecewise_linear([10, 25, 40], n=81, seed=s) for s in range(2)])
    query = query_from_keys(train[0], "toy", "lift the box", 3)
    longer = resample_keys(train[0], len(train[0]) + 4)  # the same motion over more keys
    assert retrieved_keys([longer, train[1]], query).source_keys == len(longer)  # nearer by conditioning
    picked = retrieved_keys([longer, train[1]], query, key_count_weight=100.0)
    assert picked.source_keys == len(train[1]) == query.n_keys


class _Recorder(torch.nn.Module):
    """A denoiser that records its inputs and predicts a fixed x0."""

    def __init__(self, x0: torch.Tensor):
        super().__init__()
        self.x0, self.calls = x0, []

    def forward(self, x, n, cond, mask, text, bps):
        self.calls.append((x.clone(), int(n[0])))
        return self.x0.clone()


def _inputs(gen, seed: int = 0):
    g = torch.Generator().manual_seed(seed)
    c = gen.shape.channels
    cond, mask = torch.randn(1, 8, c, generator=g), (torch.rand(1, 8, c, generator=g) < 0.3).float()
    return cond * mask, mask, torch.zeros(1, 16), torch.zeros(1, 64), torch.randn(1, 8, c, generator=g)


@pytest.mark.parametrize("sampler", ["ddim", "ddpm"])
def test_strength_one_is_the_plain_sampler(sampler: str):
    gen, _, _ = tiny_generator([piecewise_linear([20])])
    cond, mask, text, bps, x_init = _inputs(gen)
    plain = gen.diffusion.sample(gen.model, cond, mask, text, bps, sampler, 6, torch.Generator().manual_seed(3))
    init = gen.diffusion.sample(gen.model, cond, mask, text, bps, sampler, 6, torch.Generator().manual_seed(3),
                                x_init, 1.0)  # fmt: skip
    assert torch.equal(plain, init)


def test_partial_strength_starts_from_the_diffused_init_and_runs_the_remaining_steps():
    gen, _, _ = tiny_generator([piecewise_linear([20])])  # 20 diffusion steps
    cond, mask, text, bps, x_init = _inputs(gen)
    rec = _Recorder(torch.zeros_like(x_init))
    out = gen.diffusion.sample(rec, cond, mask, text, bps, "ddim", 20, torch.Generator().manual_seed(5), x_init, 0.5)
    steps = [n for _, n in rec.calls]
    assert steps == list(range(9, -1, -1))  # 0.5 * 19 = 9.5: steps 9 .. 0
    noise = torch.randn(x_init.shape, generator=torch.Generator().manual_seed(5))
    a = gen.diffusion.abar[9].item()
    clean = mask * cond + (1 - mask) * x_init  # the condition replaces the init where masked
    torch.testing.assert_close(rec.calls[0][0], math.sqrt(a) * clean + math.sqrt(1 - a) * noise)
    torch.testing.assert_close(out, mask * cond)  # masked: the condition; elsewhere: the x0 prediction (0)
    with pytest.raises(ValueError, match="strength"):
        gen.diffusion.sample(rec, cond, mask, text, bps, "ddim", 20, None, x_init, 0.0)


@pytest.mark.parametrize("strength", [0.3, 0.7, 1.0])
@pytest.mark.parametrize("timing", ["model", "retrieval"])
def test_retrieval_init_respects_the_masks(strength: float, timing: str):
    seqs = [piecewise_linear(list(range(6, 80, 6)), n=81, seed=s) for s in range(3)]
    gen, _, keys = tiny_generator(seqs)  # untrained: the in-filling alone must hold the condition
    truth = _moved(keys[1], PlanarFrame(1.0, 2.0, -0.4))
    truth.obj_pos = truth.obj_pos + np.array([0.2, -0.1, 0.05])  # conditions no training motion has
    query = query_from_keys(truth, "toy", "lift the box", gen.window.waypoint_every)
    init = retrieved_keys([keys[0], keys[2]], query)
    sampling = SamplingConfig("ddim", 4, 50.0, "retrieval", strength, timing, 0.0, False, [])
    out = gen.generate_keys(query, sampling, seed=0, init=init)
    assert len(out) == len(truth) > gen.window.keys  # several windows
    np.testing.assert_allclose(out.features()[0], truth.features()[0], atol=1e-5)
    for g, xy in query.waypoints.items():
        np.testing.assert_allclose(out.obj_pos[g, :2], xy, atol=1e-4)
    np.testing.assert_allclose(out.obj_pos[-1], query.target, atol=1e-4)
    if timing == "retrieval":  # every key time that of the retrieved motion (float32 rounding)
        np.testing.assert_allclose(np.diff(out.t), np.diff(init.keys.t), atol=1e-4)
    if strength == 1.0 and timing == "model":  # the plain sampler: the init is not used
        plain = gen.generate_keys(query, SamplingConfig("ddim", 4, 50.0, "noise", 1.0, "model", 0.0, False, []), seed=0)
        np.testing.assert_array_equal(out.features(), plain.features())
    with pytest.raises(ValueError, match="retrieved keys"):
        gen.generate_keys(query, sampling, seed=0)  # a generator without a training set: noise only


def test_matched_timing_keeps_the_retrieved_times_only_for_the_same_key_count():
    seqs = [piecewise_linear(list(range(6, 80, 6)), n=81, seed=s) for s in range(2)]
    gen, _, keys = tiny_generator(seqs)
    query = query_from_keys(keys[1], "toy", "lift the box", gen.window.waypoint_every)
    same = retrieved_keys([keys[0]], query)
    other = retrieved_keys([resample_keys(keys[0], len(keys[0]) + 3)], query)
    assert same.source_keys == query.n_keys != other.source_keys

    def run(init, timing):
        sampling = SamplingConfig("ddim", 4, 50.0, "retrieval", 0.5, timing, 0.0, False, [])
        return gen.generate_keys(query, sampling, 0, init)

    np.testing.assert_array_equal(run(same, "matched").t, run(same, "retrieval").t)
    np.testing.assert_array_equal(run(other, "matched").t, run(other, "model").t)
    assert not np.allclose(run(other, "matched").t, run(other, "retrieval").t)


def test_init_hold_keeps_the_held_groups_of_the_retrieved_motion():
    seqs = [piecewise_linear(list(range(6, 80, 6)), n=81, seed=s) for s in range(3)]
    gen, _, keys = tiny_generator(seqs)  # untrained: only the hold can keep the root
    query = query_from_keys(keys[1], "toy", "lift the box", gen.window.waypoint_every)
    init = retrieved_keys([keys[0], keys[2]], query)
    first = slice(1, gen.window.keys)  # the first window's generated keys: the query's frame
    out = {}
    for hold in ([], ["root_pos", "root_rot"]):
        sampling = SamplingConfig("ddim", 4, 50.0, "retrieval", 0.5, "retrieval", 0.0, False, hold)
        out[len(hold)] = gen.generate_keys(query, sampling, seed=0, init=init)
    np.testing.assert_allclose(out[2].root_pos[first], init.keys.root_pos[first], atol=1e-4)
    assert np.abs(out[0].root_pos[first] - init.keys.root_pos[first]).max() > 1e-2
