"""The config as an artifact records it: plain containers, nothing about this machine."""

from __future__ import annotations

from typing import Any

MACHINE_KEYS = ("artifacts_root",)
"""Top-level keys that say where a run writes, not what it makes: left out of every recorded
config, so two runs of the same config in different folders write the same bytes."""


def recorded_config(cfg: Any, keys: tuple[str, ...] | None = None) -> dict[str, Any]:
    """``cfg`` (a ``RootConfig`` or a DictConfig) as plain containers, all of it or only the
    top-level ``keys``, without :data:`MACHINE_KEYS`."""
    from omegaconf import OmegaConf

    full = OmegaConf.to_container(OmegaConf.structured(cfg), enum_to_str=True)  # typed choices as their names
    assert isinstance(full, dict)
    return {k: v for k, v in full.items() if (keys is None or k in keys) and k not in MACHINE_KEYS}
