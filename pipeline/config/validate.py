"""Validation of a composed config against the schema, with one-line errors naming the file
and the key."""

from __future__ import annotations

import dataclasses
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, ListConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

from pipeline.checks import first_problem
from pipeline.config.schema import RootConfig
from pipeline.errors import ConfigError
from pipeline.paths import CONF_DIR, PROJECT_ROOT, TASKS_DIR
from pipeline.task.predicates import check_task


def validate(
    cfg: DictConfig | Mapping[str, Any],
    source: str,
    choices: dict | None = None,
    overrides: list[str] | tuple[str, ...] = (),
) -> RootConfig:
    """Return the typed ``RootConfig`` for ``cfg``; raise ``ConfigError`` naming the key.

    Args:
        cfg: the composed config (from Hydra or from params.yaml).
        source: what the config was read from, named when the key's own file is unknown.
        choices: Hydra's group choices, used to name the YAML file a bad key came from.
        overrides: command-line overrides, named when a bad key came from one of them.
    """
    node = cfg if isinstance(cfg, DictConfig) else OmegaConf.create(dict(cfg))
    try:
        _check(RootConfig, node, "")
        root: RootConfig = OmegaConf.to_object(OmegaConf.merge(OmegaConf.structured(RootConfig), node))
    except _KeyFailure as fail:
        where = locate(fail.key, node, source, choices, overrides)
        raise ConfigError(f"{where}: key '{fail.key}': {fail.reason}") from None
    except OmegaConfBaseException as exc:
        key = str(exc.full_key or "?")
        where = locate(key, node, source, choices, overrides)
        raise ConfigError(f"{where}: key '{key}': {_reason(exc)}") from None
    problem = first_problem(root)
    if problem is not None:
        key, reason = problem
        raise ConfigError(f"{locate(key, node, source, choices, overrides)}: key '{key}': {reason}")
    task_file = _rel(TASKS_DIR / f"{root.task.name}.yaml")
    if choices and choices.get("task") not in (None, root.task.name):
        raise ConfigError(f"{task_file}: 'name' is '{root.task.name}', expected '{choices['task']}'")
    check_task(root.task, task_file)
    return root


class _KeyFailure(Exception):
    def __init__(self, key: str, reason: str):
        super().__init__(key)
        self.key, self.reason = key, reason


def _check(cls, node, path: str) -> None:
    """Walk ``node`` along dataclass ``cls`` so that errors inside lists and dicts of
    dataclasses carry their full path (OmegaConf reports them relative to the element)."""
    if not isinstance(node, DictConfig):
        raise _KeyFailure(path or "<root>", f"expected a mapping for {cls.__name__}")
    hints = typing.get_type_hints(cls)
    fields = {f.name for f in dataclasses.fields(cls)}
    for key in node:
        if key not in fields:
            raise _KeyFailure(_join(path, key), "unknown key (not in the schema)")
    for name in fields:
        if name not in node or OmegaConf.is_missing(node, name):
            continue
        value, hint = node[name], hints[name]
        inner = _dataclass_of(hint)
        if inner is not None and value is not None:
            _check(inner, value, _join(path, name))
            continue
        origin, args = typing.get_origin(hint), typing.get_args(hint)
        if origin is list and args and dataclasses.is_dataclass(args[0]):
            if not isinstance(value, ListConfig):
                raise _KeyFailure(_join(path, name), "expected a list")
            for i, item in enumerate(value):
                _check(args[0], item, f"{_join(path, name)}[{i}]")
        elif origin is dict and len(args) == 2 and dataclasses.is_dataclass(args[1]):
            if not isinstance(value, DictConfig):
                raise _KeyFailure(_join(path, name), "expected a mapping")
            for k in value:
                _check(args[1], value[k], _join(path, f"{name}.{k}"))
        try:
            _convert(hint, value)
        except OmegaConfBaseException as exc:
            raise _KeyFailure(_join(path, name), _reason(exc)) from None


def _convert(hint, value) -> None:
    """Type-check a leaf or container through OmegaConf's own conversion rules."""
    if _dataclass_of(hint) is not None or value is None:
        return

    box = dataclasses.make_dataclass("_Box", [("v", hint)])
    OmegaConf.merge(OmegaConf.structured(box), {"v": value})


def _dataclass_of(hint):
    if dataclasses.is_dataclass(hint):
        return hint
    args = [a for a in typing.get_args(hint) if a is not type(None)]
    if typing.get_origin(hint) in (typing.Union, __import__("types").UnionType) and (
        len(args) == 1 and dataclasses.is_dataclass(args[0])
    ):
        return args[0]
    return None


def _join(path: str, key) -> str:
    return f"{path}.{key}" if path else str(key)


def _reason(exc: OmegaConfBaseException) -> str:
    name = type(exc).__name__
    if name == "MissingMandatoryValue":
        return "missing value"
    if name in ("ConfigAttributeError", "ConfigKeyError"):
        return "unknown key (not in the schema)"
    return str(exc).splitlines()[0].strip()


def _rel(path: Path) -> str:
    try:
        return str(path.relative_to(PROJECT_ROOT))
    except ValueError:
        return str(path)


def locate(key: str, cfg: DictConfig, source: str, choices, overrides) -> str:
    """Best guess of where ``key`` was set: a command-line override, the task file, the
    group file or profile that holds it, or ``source``."""
    for ov in overrides:
        if ov.lstrip("+~").split("=", 1)[0] == key.split("[")[0]:
            return f"command line override '{ov}'"
    top = key.partition(".")[0]
    if top == "task":
        name = OmegaConf.select(cfg, "task.name", default=None) or (choices or {}).get("task")
        return _rel(TASKS_DIR / f"{name}.yaml") if name else source
    if not choices:
        return source
    candidates = []
    parts = key.split("[")[0].split(".")
    for n in range(len(parts) - 1, 0, -1):  # the deepest group first (control/locomotion, then control)
        group = "/".join(parts[:n])
        if choices.get(group):
            candidates.append((CONF_DIR / group / f"{choices[group]}.yaml", key[len(group) + 1 :]))
    if choices.get("profile"):
        candidates.append((CONF_DIR / "profile" / f"{choices['profile']}.yaml", key))
    candidates.append((CONF_DIR / "config.yaml", key))
    for path, sub in candidates:
        if path.exists() and sub and _holds(OmegaConf.load(path), sub):
            return _rel(path)
    return _rel(candidates[0][0]) if choices.get(top) else source


def _holds(cfg: DictConfig, key: str) -> bool:
    parts = key.replace("[", ".").replace("]", "").split(".")
    node: Any = cfg
    for part in parts:
        if isinstance(node, DictConfig) and part in node:
            node = node[part]
        elif isinstance(node, ListConfig) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
        else:
            return False
    return True
