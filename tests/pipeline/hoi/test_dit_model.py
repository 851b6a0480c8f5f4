import itertools
from pathlib import Path

import numpy as np
import pytest
import torch
from hoi_synth import piecewise_linear, tiny_generator

from pipeline.hoi.config import TrainConfig
from pipeline.hoi.dataset import make_batch
from pipeline.hoi.dit.configuration_dit import SamplingConfig
from pipeline.hoi.generator import HoiGenerator
from pipeline.hoi.masks import condition_mask
from pipeline.hoi.query import query_from_keys
from pipeline.hoi.training import load_checkpoint, lr_at, train
from pipeline.hoi.windows import Window

torch.set_num_threads(1)


def _cfg(steps: int, ema_decay: float = 0.0, schedule: str = "constant") -> TrainConfig:
    return TrainConfig(steps=steps, batch_size=8, lr=2e-3, weight_decay=0.0, grad_clip=1.0, ema_decay=ema_decay,
                       lr_schedule=schedule, warmup_steps=10, min_lr_ratio=0.1, noise_max_fraction=1.0,
                       log_every=10, checkpoint_every=20, resume=True)  # fmt: skip


def test_cosine_schedule_warms_up_then_decays_to_the_floor():
    cfg = _cfg(110, schedule="cosine")
    lrs = [lr_at(s, cfg) for s in range(1, 111)]
    assert lrs[0] == pytest.approx(2e-4) and lrs[9] == pytest.approx(2e-3)  # linear warm-up over 10
    assert all(a >= b for a, b in itertools.pairwise(lrs[9:]))  # then non-increasing
    assert lrs[-1] == pytest.approx(2e-4)  # min_lr_ratio at the last step
    assert lr_at(60, cfg) == pytest.approx(2e-3 * (0.1 + 0.9 * 0.5))  # half-way down the cosine
    assert all(lr_at(s, _cfg(110)) == 2e-3 for s in (1, 50, 110))
    with pytest.raises(ValueError, match=r"'step' is not a valid LrSchedule"):
        lr_at(1, _cfg(10, schedule="step"))


def test_loss_falls_on_tiny_overfit_set(tmp_path: Path):
    gen, samples, _ = tiny_generator([piecewise_linear([10, 25, 40], seed=s) for s in range(2)])
    rng = np.random.default_rng(0)
    batch = make_batch(samples[:8], gen.contexts, gen.normalizer, rng)
    g = torch.Generator().manual_seed(0)
    before = np.mean([gen.diffusion.loss(gen.model, batch, g).item() for _ in range(5)])
    result = train(gen, samples, _cfg(150), tmp_path / "ck.pt", tmp_path / "live", 0, "fp")
    g = torch.Generator().manual_seed(0)
    after = np.mean([gen.diffusion.loss(gen.model, batch, g).item() for _ in range(5)])
    assert after < 0.6 * before, (before, after)
    assert (tmp_path / "live" / "plots" / "metrics" / "train" / "loss.tsv").exists()
    assert result.steps == 150 and load_checkpoint(tmp_path / "ck.pt")["step"] == 150


@pytest.mark.parametrize("ema_decay", [0.0, 0.9])
def test_resume_continues_exactly(tmp_path: Path, ema_decay: float):
    seqs = [piecewise_linear([12, 30], seed=3)]
    gen_a, samples, _ = tiny_generator(seqs)
    full = train(gen_a, samples, _cfg(40, ema_decay), tmp_path / "a.pt", None, 0, "fp")
    gen_b, _, _ = tiny_generator(seqs)
    train(gen_b, samples, _cfg(20, ema_decay), tmp_path / "b.pt", None, 0, "fp")
    gen_c, _, _ = tiny_generator(seqs, seed=99)  # different init: must be replaced by the checkpoint
    resumed = train(gen_c, samples, _cfg(40, ema_decay), tmp_path / "b.pt", None, 0, "fp")
    assert resumed.resumed_from == 20
    assert resumed.losses[-1][1] == full.losses[-1][1]
    # The generators sample with the same weights (the EMA ones when enabled), as stored.
    for a, c in zip(gen_a.model.state_dict().values(), gen_c.model.state_dict().values(), strict=True):
        assert torch.equal(a, c)
    stored = load_checkpoint(tmp_path / "b.pt")
    assert ("trained" in stored) == (ema_decay > 0)
    for k, v in gen_c.model.state_dict().items():
        assert torch.equal(stored["generator"]["model"][k], v)
    if ema_decay > 0:
        assert any(not torch.equal(stored["trained"][k], v) for k, v in gen_c.model.state_dict().items())


def test_masks_respected_in_samples_ddpm_and_ddim():
    seqs = [piecewise_linear([10, 25, 40], n=81, seed=1)]
    gen, _, keys = tiny_generator(seqs)  # untrained: the in-filling alone must hold the condition
    query = query_from_keys(keys[0], "toy", "lift the box", gen.window.waypoint_every)
    for sampler in ("ddpm", "ddim"):
        out = gen.generate_keys(query, SamplingConfig(sampler, 4, 50.0, "noise", 1.0, "model", 0.0, False, []), seed=0)
        assert len(out) == len(keys[0])
        np.testing.assert_allclose(out.features()[0], keys[0].features()[0], atol=1e-5)
        for g, xy in query.waypoints.items():
            np.testing.assert_allclose(out.obj_pos[g, :2], xy, atol=1e-4)
        np.testing.assert_allclose(out.obj_pos[-1], query.target, atol=1e-4)


def test_condition_mask_layout_and_checkpoint_round_trip(tmp_path: Path):
    gen, _, keys = tiny_generator([piecewise_linear([20])])
    lay = keys[0].layout
    mask = condition_mask(Window(start=6, prefix=2, is_last=True), 8, lay, 3)
    assert mask[:2].all() and mask[-1, 1 + lay.slices["obj_pos"].start : 1 + lay.slices["obj_pos"].stop].all()
    xy = 1 + lay.slices["obj_pos"].start
    assert mask[3, xy] == 1 and mask[3].sum() == 2  # key 9 is a waypoint (every 3rd)
    clone = HoiGenerator.from_state(gen.state())
    for a, b in zip(clone.model.state_dict().values(), gen.model.state_dict().values(), strict=True):
        assert torch.equal(a, b)


def test_noise_max_fraction_draws_only_the_low_noise_steps_and_sampling_must_stay_there():
    from pipeline.hoi.diffusion import Diffusion
    from pipeline.hoi.dit.configuration_dit import DiffusionConfig
    from pipeline.hoi.generator import check_sampling

    seen = []

    def model(x, n, *rest):
        seen.append(n.clone())
        return torch.zeros_like(x)

    diff = Diffusion(DiffusionConfig(100, "cosine"))
    batch = {k: torch.zeros(256, 4, 3) for k in ("x", "cond", "mask")} | {"text": None, "bps": None}
    diff.loss(model, batch, torch.Generator().manual_seed(0), max_fraction=0.3)
    diff.loss(model, batch, torch.Generator().manual_seed(0))
    assert int(seen[0].max()) == 29 and int(seen[0].min()) == 0  # steps 0..29 of 100
    assert int(seen[1].max()) > 90
    ok = SamplingConfig("ddim", 20, 50.0, "retrieval", 0.3, "matched", 0.2, True, [])
    check_sampling(ok, 0.3)
    with pytest.raises(ValueError, match="noise_max_fraction"):
        check_sampling(SamplingConfig("ddim", 20, 50.0, "retrieval", 0.5, "matched", 0.2, True, []), 0.3)
    with pytest.raises(ValueError, match="noise_max_fraction"):
        check_sampling(SamplingConfig("ddim", 20, 50.0, "noise", 0.3, "matched", 0.2, True, []), 0.3)
    with pytest.raises(ValueError, match="init_hold"):
        check_sampling(SamplingConfig("ddim", 20, 50.0, "retrieval", 0.3, "matched", 0.2, True, ["pelvis"]), 1.0)
