"""Tiny real LeRobot checkpoints for the evaluation tests (no training: their weights are
random, their layout is the project's: 70-D state, 64x64 ego camera, 23-D hybrid action)."""

from __future__ import annotations

import json
from pathlib import Path


def write_act_checkpoint(out: Path, task: str, action_std: float, chunk: int = 5) -> Path:
    """An untrained ACT ``pretrained_model/`` with its processors at ``out``, its actions
    ``action_std`` times the network's output around zero, trained (says its
    train_config.json) on ``task``."""
    import torch
    from lerobot.configs.types import FeatureType, PolicyFeature
    from lerobot.policies.act.configuration_act import ACTConfig
    from lerobot.policies.act.modeling_act import ACTPolicy
    from lerobot.policies.factory import make_pre_post_processors

    cfg = ACTConfig(
        input_features={"observation.state": PolicyFeature(FeatureType.STATE, (70,)),
                        "observation.images.ego": PolicyFeature(FeatureType.VISUAL, (3, 64, 64))},
        output_features={"action": PolicyFeature(FeatureType.ACTION, (23,))},
        chunk_size=chunk, n_action_steps=chunk, dim_model=32, n_heads=2, dim_feedforward=64, n_encoder_layers=1,
        n_decoder_layers=1, use_vae=False, pretrained_backbone_weights=None, device="cpu",
    )  # fmt: skip
    torch.manual_seed(0)
    policy = ACTPolicy(cfg)
    stats = {"observation.state": {"mean": torch.zeros(70), "std": torch.ones(70)},
             "observation.images.ego": {"mean": torch.zeros(3, 1, 1), "std": torch.ones(3, 1, 1)},
             "action": {"mean": torch.zeros(23), "std": torch.full((23,), action_std)}}  # fmt: skip
    pre, post = make_pre_post_processors(cfg, dataset_stats=stats)
    for part in (policy, pre, post):
        part.save_pretrained(out)
    (out / "train_config.json").write_text(json.dumps({"dataset": {"repo_id": f"hoiforge/{task}_generate_demos"}}))
    return out
