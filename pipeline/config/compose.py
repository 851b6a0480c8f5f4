"""Composing ``conf/`` with Hydra's compose API, turning Hydra's errors into one line."""

from __future__ import annotations

import contextlib
import re
from pathlib import Path

import yaml
from omegaconf import DictConfig, OmegaConf

from pipeline.config.digest import register_resolvers
from pipeline.errors import ConfigError
from pipeline.paths import CONF_DIR

CONFIG_NAME = "config"


def compose(overrides: list[str] | None = None, return_choices: bool = False):
    """Compose ``conf/config.yaml`` with ``overrides`` (Hydra override syntax).

    Returns the config, or ``(config, group_choices)`` when ``return_choices`` is set.
    """
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    overrides = list(overrides or [])
    register_resolvers()
    GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(str(CONF_DIR), version_base=None):
            cfg = hydra_compose(CONFIG_NAME, overrides=overrides, return_hydra_config=True)
    except (HydraException, OmegaConfBaseException) as exc:
        raise ConfigError(hydra_error_line(exc, overrides)) from None
    except yaml.YAMLError as exc:
        raise ConfigError(yaml_error_line(exc)) from None
    finally:
        GlobalHydra.instance().clear()
    choices = OmegaConf.to_container(cfg.hydra.runtime.choices)
    if not cfg.get("task"):  # an empty task file composes to None; interpolations of task.* would fail
        raise ConfigError(f"tasks/{choices.get('task')}.yaml: empty task file (a task needs name, description, ...)")
    try:
        with_hydra = OmegaConf.to_container(cfg, resolve=True)
    except OmegaConfBaseException as exc:
        key = getattr(exc, "full_key", None) or "?"
        raise ConfigError(f"conf/: key '{key}': {str(exc).splitlines()[0]}") from None
    with_hydra.pop("hydra")
    plain: DictConfig = OmegaConf.create(with_hydra)
    return (plain, choices) if return_choices else plain


def hydra_error_line(exc: Exception, overrides: list[str]) -> str:
    """One line for a Hydra composition error (Hydra's own messages span several lines)."""
    text = str(exc)
    missing = re.search(r"Could not find '([^']+)/([^']+)'", text)
    if missing:
        group, option = missing.groups()
        folder = CONF_DIR / group
        options = sorted(p.stem for p in folder.glob("*.yaml")) if folder.exists() else []
        where = "tasks/" if group == "task" else f"conf/{group}/"
        return f"unknown {group} '{option}': no {where}{option}.yaml (available: {', '.join(options) or 'none'})"
    bad = re.search(r"Could not override '([^']+)'", text) or re.search(r"Key '([^']+)' is not in struct", text)
    if bad:
        key = bad.group(1)
        return f"command line: unknown config key '{key}' (not in conf/; see `--cfg job`)"
    first = next((line.strip() for line in text.splitlines() if line.strip()), type(exc).__name__)
    return f"conf/: {first}"


def yaml_error_line(exc: yaml.YAMLError) -> str:
    mark = getattr(exc, "problem_mark", None)
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    if mark is None:
        return f"conf/: invalid YAML: {problem}"
    path = Path(mark.name)
    with contextlib.suppress(ValueError):
        path = path.resolve().relative_to(CONF_DIR.parent)
    return f"{path}: invalid YAML at line {mark.line + 1}, column {mark.column + 1}: {problem}"


def load_params(path: Path) -> DictConfig:
    """Read a composed config dumped to YAML (``params.yaml`` under DVC)."""
    if not path.exists():
        raise ConfigError(f"{path}: params file not found (recompose with `make params`)")
    try:
        return OmegaConf.load(path)
    except Exception as exc:  # YAML errors come in many types
        raise ConfigError(f"{path}: unreadable YAML: {str(exc).splitlines()[0]}") from None
