"""Shared generation fixtures: a task's smoke-profile source demo and annotation, made once."""

from __future__ import annotations

import pytest

from pipeline.artifacts.paths import ArtifactPaths
from stages import annotate_skills, source_demo
from tests.conftest import load_config


@pytest.fixture(scope="session")
def annotated_root(tmp_path_factory):
    """``annotated_root(task)``: a scratch artifacts root with the task's source demo and its
    skill annotation (smoke profile), built on first use and shared by the tests after."""
    roots = {}

    def get(task: str):
        if task not in roots:
            root = tmp_path_factory.mktemp(f"artifacts_{task}")
            cfg = load_config(f"task={task}", "profile=smoke")
            paths = ArtifactPaths(root, task)
            source_demo.run(cfg, paths)
            annotate_skills.run(cfg, paths)
            roots[task] = root
        return roots[task]

    return get
