"""The project's LeRobot policies (flow, hoi_groot): built by LeRobot's factory, trainable,
chunked execution, save/load through LeRobot's format."""

import numpy as np
import pytest
import torch

from pipeline.policy.data import BatchSampler, load_policy_data
from pipeline.policy.factory import POLICY_TYPES, make_config, make_policy_and_processors
from pipeline.policy.runtime import load_policy

SMALL = {
    "flow": {"image_size": 32, "vision_channels": [16, 32], "dim_model": 32, "n_heads": 2, "n_encoder_layers": 1,
             "n_decoder_layers": 1, "dim_feedforward": 64, "text_encoder": "hashing", "text_dim": 64},
    "groot": {"image_size": 32, "patch_size": 8, "dim_model": 32, "n_heads": 2, "n_vision_layers": 1,
              "n_backbone_layers": 1, "n_dit_layers": 1, "text_encoder": "hashing", "text_dim": 64},
}  # fmt: skip


def build(choice, tiny_dataset, tmp_path):
    from lerobot.datasets.utils import dataset_to_policy_features

    data = load_policy_data(tiny_dataset, ["ego"], tmp_path / "cache", 70, 23)
    cfg = make_config(choice, SMALL[choice])
    feats = dataset_to_policy_features(data.meta.features)
    cfg.input_features = {k: feats[k] for k in ("observation.state", "observation.images.ego")}
    policy, pre, post = make_policy_and_processors(cfg, data.meta)
    sampler = BatchSampler(data, data.frames_of([0, 1, 2]), cfg.observation_delta_indices, cfg.action_delta_indices)
    return policy, pre, post, sampler


@pytest.mark.parametrize("choice", ["flow", "groot"])
def test_registered_with_lerobot(choice):
    from lerobot.configs.policies import PreTrainedConfig
    from lerobot.policies.factory import get_policy_class

    cfg = make_config(choice, {})
    assert cfg.type == POLICY_TYPES[choice] and cfg.type in PreTrainedConfig.get_known_choices()
    assert get_policy_class(cfg.type).__name__.endswith("Policy")


@pytest.mark.parametrize("choice", ["flow", "groot"])
def test_loss_falls_and_actions_come_back_in_dataset_units(choice, tiny_dataset, tmp_path):
    torch.manual_seed(0)
    policy, pre, post, sampler = build(choice, tiny_dataset, tmp_path)
    opt = torch.optim.AdamW(policy.parameters(), lr=3e-3)
    rng = np.random.default_rng(0)
    policy.train()
    losses = []
    for _ in range(60):
        loss, _ = policy.forward(pre(sampler.sample(rng, 16)))
        opt.zero_grad()
        loss.backward()
        opt.step()
        losses.append(loss.item())
    assert np.mean(losses[-10:]) < 0.7 * np.mean(losses[:10])
    # Save in LeRobot's format and load through the evaluate contract.
    out = tmp_path / "pretrained_model"
    policy.save_pretrained(out)
    pre.save_pretrained(out)
    post.save_pretrained(out)
    loaded = load_policy(out)
    loaded.reset()
    b = sampler.batch_at(np.array([5, 40]))
    obs = {"observation.state": b["observation.state"], "observation.images.ego": b["observation.images.ego"],
           "task": b["task"]}  # fmt: skip
    chunk_calls = []
    inner = loaded.policy.predict_action_chunk
    loaded.policy.predict_action_chunk = lambda batch, **kw: chunk_calls.append(1) or inner(batch)
    actions = [loaded.select_action(obs) for _ in range(9)]
    assert all(a.shape == (2, 23) and a.dtype == torch.float32 for a in actions)
    assert len(chunk_calls) == 2  # n_action_steps = 8: a new chunk at calls 1 and 9
    # Same weights, same seed: the loaded policy predicts what the trained one does, and its
    # output is the network's [-1, 1] action mapped back onto the dataset's min/max.
    policy.eval()
    policy.reset()
    torch.manual_seed(1)
    raw = policy.select_action(pre(dict(obs)))
    lo, hi = (torch.as_tensor(sampler.data.meta.stats["action"][k], dtype=torch.float32) for k in ("min", "max"))
    loaded.reset()
    torch.manual_seed(1)
    torch.testing.assert_close(loaded.select_action(obs), (raw + 1) / 2 * (hi - lo) + lo, rtol=1e-4, atol=1e-4)


def test_groot_embodiment_selects_its_own_weights(tiny_dataset, tmp_path):
    torch.manual_seed(0)
    policy, pre, _, sampler = build("groot", tiny_dataset, tmp_path)
    with torch.no_grad():  # give embodiment 1 different state-encoder weights than embodiment 0
        policy.model.state_encoder.l1.weight[1].normal_()
    b = pre(sampler.batch_at(np.array([3])))
    policy.eval()
    outs = []
    for e in (0, 1):
        torch.manual_seed(0)
        outs.append(policy.predict_action_chunk({**b, "embodiment_id": e}))
    assert not torch.allclose(outs[0], outs[1])
