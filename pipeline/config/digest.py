"""A short digest of a config subtree, as the OmegaConf resolver ``hoiforge.digest``.

``conf/config.yaml`` sets ``task_digest: ${hoiforge.digest:${task}}`` so that a DVC stage can
declare the task by ``task.name`` and ``task_digest`` (two columns in ``dvc exp show``) instead of
the whole task tree (fixtures, objects, skills: cells hundreds of characters wide), and still
re-run when any task value changes, including a ``dvc exp run -S task.KEY=VALUE`` override.

The resolver is registered by ``pipeline.config.compose`` (stages, tests) and, for DVC's own
composition (``dvc exp run -S``, ``scripts/compose_params.py``), by ``hydra_plugins/``, which
Hydra imports when DVC scans the repository for plugins.
"""

from __future__ import annotations

import hashlib
import json

from omegaconf import OmegaConf

RESOLVER = "hoiforge.digest"


def tree_digest(node) -> str:
    """The first 12 hex digits of the SHA-256 of a subtree's canonical JSON (keys sorted)."""
    data = OmegaConf.to_container(node, resolve=True) if OmegaConf.is_config(node) else node
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def register_resolvers() -> None:
    if not OmegaConf.has_resolver(RESOLVER):
        OmegaConf.register_new_resolver(RESOLVER, tree_digest)
