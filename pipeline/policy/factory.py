"""Policy choice -> LeRobot config, policy and processors, all through LeRobot's factory
(``PreTrainedConfig`` registry, ``make_policy``, ``make_pre_post_processors``), so the stage
builds the project's policies and LeRobot's own ``act`` / ``diffusion`` the same way."""

from __future__ import annotations

import dataclasses

from pipeline.errors import HoiforgeError

# train_policy.policy -> LeRobot policy type. LeRobot registers ``groot`` itself (NVIDIA's 3B
# GR00T N1.5, which needs downloads and flash-attn), so the project's GR00T-style policy is
# ``hoi_groot``.
POLICY_TYPES = {"flow": "flow", "groot": "hoi_groot", "act": "act", "diffusion": "diffusion"}


def register() -> None:
    """Make ``flow`` and ``hoi_groot`` known to LeRobot (importing their configuration modules)."""
    import pipeline.policy.flow
    import pipeline.policy.hoi_groot  # noqa: F401


def policy_type(choice: str) -> str:
    if choice not in POLICY_TYPES:
        raise HoiforgeError(f"train_policy.policy: '{choice}' is not one of {sorted(POLICY_TYPES)}")
    return POLICY_TYPES[choice]


def make_config(choice: str, args: dict, device: str = "cpu"):
    """The LeRobot config of ``choice`` with ``args`` (its fields) set; unknown fields and
    invalid values are one-line errors naming ``train_policy.policies.<choice>``."""
    register()
    import lerobot.policies.factory  # noqa: F401  registers LeRobot's own policy types
    from lerobot.configs.policies import PreTrainedConfig

    cls = PreTrainedConfig.get_choice_class(policy_type(choice))
    known = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(args) - known)
    if unknown:
        raise HoiforgeError(f"train_policy.policies.{choice}: unknown field(s) {unknown} of {cls.__name__}")
    try:
        return cls(**{**args, "device": device, "push_to_hub": False})
    except (ValueError, TypeError, NotImplementedError) as e:
        raise HoiforgeError(f"train_policy.policies.{choice}: {e}") from e


def make_policy_and_processors(cfg, meta):
    """Policy (fresh weights, features from the dataset) and its processors (dataset stats)."""
    from lerobot.policies.factory import make_policy, make_pre_post_processors

    try:
        policy = make_policy(cfg, ds_meta=meta)
    except ValueError as e:
        raise HoiforgeError(f"{meta.root}: {cfg.type} cannot train on this dataset ({e})") from e
    pre, post = make_pre_post_processors(cfg, dataset_stats=meta.stats)
    return policy, pre, post
