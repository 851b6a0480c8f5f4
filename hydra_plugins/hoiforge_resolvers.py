"""Registers hoiforge's OmegaConf resolvers when Hydra scans for plugins.

DVC's Hydra integration (``dvc exp run -S``) composes ``conf/`` in its own process and loads
Hydra plugins from the repository root (``hydra.plugins_path``, the root by default); Hydra
imports every module of the ``hydra_plugins`` namespace package it finds. This is the only way
a resolver such as ``hoiforge.digest`` (see ``pipeline/config/digest.py``) reaches that process.
"""

from pipeline.config.digest import register_resolvers

register_resolvers()
