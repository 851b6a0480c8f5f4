"""Loading a trained policy for closed-loop use (the contract in docs/policy.md).

Any ``pretrained_model/`` the ``train_policy`` stage writes (``flow``, ``hoi_groot``, LeRobot's
``act`` and ``diffusion``) loads the same way: LeRobot's factory builds the policy from
``config.json`` + ``model.safetensors`` and its pre/post processors from the JSON files saved
beside it, so what runs here is exactly what ``lerobot-eval`` would run.
"""

from __future__ import annotations

import json
from pathlib import Path

import torch

from pipeline.artifacts.errors import ArtifactError, require_dir

# The policy types whose chunk follows from the current observation alone (``predict_chunk``);
# LeRobot's diffusion policy also needs the previous ones its queue holds.
CHUNK_FROM_OBSERVATION = ("flow", "hoi_groot", "act")


class LoadedPolicy:
    """A policy with its processors: ``select_action`` takes raw observations (dataset units,
    images in [0, 1]) and returns actions in the dataset's units."""

    def __init__(self, policy, preprocessor, postprocessor, path: Path):
        self.policy, self.preprocessor, self.postprocessor, self.path = policy, preprocessor, postprocessor, path
        self.config = policy.config

    @property
    def type(self) -> str:
        return self.config.type

    def reset(self) -> None:
        """Start of an episode: clears the action queue (and the processors' state)."""
        self.policy.reset()
        self.preprocessor.reset()
        self.postprocessor.reset()

    @torch.no_grad()
    def select_action(self, batch: dict) -> torch.Tensor:
        """``batch``: ``observation.state`` [B, 70], ``observation.images.<cam>`` [B, 3, H, W]
        in [0, 1], ``task`` list[str]. Returns [B, action_dim] float32 on the CPU."""
        obs = self.preprocessor(dict(batch))
        action = self.policy.select_action(obs)
        return self.postprocessor(action).to("cpu", torch.float32)

    @torch.no_grad()
    def predict_chunk(self, batch: dict) -> torch.Tensor:
        """The whole next chunk from one observation (``batch`` as for ``select_action``), in
        the dataset's units: [B, chunk_size, action_dim]. Leaves the action queue alone. For
        the types in ``CHUNK_FROM_OBSERVATION``."""
        obs = self.preprocessor(dict(batch))
        chunk = self.policy.predict_action_chunk(obs)
        return self.postprocessor(chunk).to("cpu", torch.float32)


def load_policy(path: str | Path, device: str = "cpu") -> LoadedPolicy:
    """Load a ``pretrained_model/`` folder (any of the four policy types).

    Raises:
        MissingArtifactError: ``path`` does not exist.
        ArtifactError: ``path`` is not a LeRobot policy folder.
    """
    from lerobot.configs.policies import PreTrainedConfig
    from lerobot.policies.factory import get_policy_class, make_pre_post_processors

    from pipeline.policy.factory import register

    register()

    p = Path(path)
    require_dir(p, "policy (pretrained_model/)")
    for name in ("config.json", "model.safetensors", "policy_preprocessor.json", "policy_postprocessor.json"):
        if not (p / name).is_file():
            raise ArtifactError(p, f"not a LeRobot policy folder (no {name})")
    try:
        kind = json.loads((p / "config.json").read_text())["type"]
        cfg = PreTrainedConfig.from_pretrained(p)
    except (KeyError, ValueError, OSError) as e:
        raise ArtifactError(p / "config.json", f"unreadable policy config ({type(e).__name__}: {e})") from e
    cfg.device = device
    policy = get_policy_class(kind).from_pretrained(p, config=cfg)
    policy.eval()
    overrides = {"device_processor": {"device": device}}
    pre, post = make_pre_post_processors(cfg, pretrained_path=str(p), preprocessor_overrides=overrides)
    return LoadedPolicy(policy, pre, post, p)
