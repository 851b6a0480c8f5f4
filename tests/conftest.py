"""Shared fixtures: composed configs, built scenes, and scratch copies of the project."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from pipeline.config.compose import compose
from pipeline.config.validate import validate
from pipeline.paths import PROJECT_ROOT, TASKS_DIR

TASKS = sorted(p.stem for p in TASKS_DIR.glob("*.yaml"))
ROOT_ONLY = {".venv", "artifacts", "assets", ".git", ".pytest_cache", ".ruff_cache"}


def _ignore(folder: str, names: list[str]) -> set[str]:
    skip = {n for n in names if n == "__pycache__"}
    if Path(folder) == PROJECT_ROOT:
        skip |= ROOT_ONLY & set(names)
    if Path(folder) == PROJECT_ROOT / ".dvc":
        skip |= {"tmp", "cache"} & set(names)
    return skip


def load_config(*overrides: str):
    cfg, choices = compose(list(overrides), return_choices=True)
    return validate(cfg, "conf/", choices=choices, overrides=list(overrides))


@pytest.fixture(scope="session")
def scenes():
    """Built scenes per task (smoke profile), shared across tests."""
    from pipeline.sim.scene import build_scene

    cache = {}

    def get(task: str):
        if task not in cache:
            cfg = load_config(f"task={task}", "profile=smoke")
            cache[task] = (cfg, build_scene(cfg.robot, cfg.task, cfg.sim))
        return cache[task]

    return get


def copy_project(dest: Path) -> Path:
    """A scratch copy of the project (sources and configs; the fetched model is linked)."""
    shutil.copytree(PROJECT_ROOT, dest, ignore=_ignore, symlinks=True)
    (dest / "assets").mkdir()
    (dest / "assets" / "g1").symlink_to(PROJECT_ROOT / "assets" / "g1")
    return dest


def run_in(project: Path, *args: str, check: bool = False) -> subprocess.CompletedProcess:
    """Run a command in a project copy with the venv first on PATH and no PYTHONPATH."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    env.setdefault("MUJOCO_GL", "egl")
    env["HF_HUB_OFFLINE"] = "1"
    proc = subprocess.run(list(args), cwd=project, env=env, capture_output=True, text=True, timeout=900)
    if check and proc.returncode != 0:
        raise AssertionError(f"{args} failed ({proc.returncode}):\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return proc


@pytest.fixture
def project(tmp_path) -> Path:
    return copy_project(tmp_path / "project")


@pytest.fixture(scope="session")
def annotated_root(tmp_path_factory):
    """``annotated_root(task)``: a scratch artifacts root with the task's source demo and its
    skill annotation (smoke profile), built on first use and shared by the tests after."""
    from pipeline.artifacts.paths import ArtifactPaths
    from pipeline.skills.annotate import annotate_source
    from pipeline.sources.demo import record_source_demo

    roots = {}

    def get(task: str):
        if task not in roots:
            root = tmp_path_factory.mktemp(f"artifacts_{task}")
            cfg = load_config(f"task={task}", "profile=smoke")
            paths = ArtifactPaths(root, task)
            record_source_demo(cfg, paths)
            annotate_source(cfg, paths)
            roots[task] = root
        return roots[task]

    return get
