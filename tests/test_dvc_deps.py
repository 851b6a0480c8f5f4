"""dvc.yaml's code deps are what each stage's command imports (scripts/dvc_deps.py)."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest

from pipeline.paths import PROJECT_ROOT
from scripts.dvc_deps import fixed_text, problems, required_deps


def test_every_stage_lists_what_its_command_imports():
    found = problems(PROJECT_ROOT, PROJECT_ROOT / "dvc.yaml")
    assert not found, "\n".join([*found, "fix: python scripts/dvc_deps.py --fix"])


def test_annotate_skills_needs_the_action_layout():
    # The case that started it: annotation reads the hybrid action layout via the schema.
    deps = required_deps(PROJECT_ROOT, "python -m stages.annotate_skills --params params.yaml")
    assert "pipeline/robot" in deps and "pipeline/control" in deps
    assert deps["stages/annotate_skills.py"] == ["stages.annotate_skills"]


def write_project(root: Path, files: dict[str, str]) -> Path:
    for rel, text in files.items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text))
    return root


@pytest.fixture
def tiny(tmp_path) -> Path:
    """A stage reading a schema-only package (empty ``__init__``) and two code packages."""
    return write_project(
        tmp_path,
        {
            "stages/__init__.py": '"""Stages."""\n',
            "stages/run.py": """\
                from typing import TYPE_CHECKING

                from pipeline.gen.config import GenConfig

                if TYPE_CHECKING:
                    from pipeline.hoi import model


                def main():
                    from pipeline.sim import env  # lazy: still a dep
                """,
            "pipeline/__init__.py": "import os\n",
            "pipeline/gen/__init__.py": "",
            "pipeline/gen/config.py": "GenConfig = 1\n",
            "pipeline/gen/trial.py": "",
            "pipeline/sim/__init__.py": "",
            "pipeline/sim/env.py": "from . import layout\n",
            "pipeline/sim/layout.py": "from ..spatial import quat\n",
            "pipeline/spatial.py": "quat = 1\n",
            "pipeline/hoi/__init__.py": "",
            "pipeline/hoi/model.py": "",
            "dvc.yaml": """\
                stages:
                  run:
                    cmd: python -m stages.run --params params.yaml
                    deps:
                      - pipeline/__init__.py
                      - pipeline/gen/config.py
                      - pipeline/sim
                      - pipeline/spatial.py
                      - stages/__init__.py
                      - stages/run.py
                      - assets/g1
                    outs:
                      - artifacts/run
                """,
        },
    )


def test_the_check_passes_an_exact_list(tiny):
    assert problems(tiny, tiny / "dvc.yaml") == []


def test_a_missing_dep_is_named_with_the_import_chain(tiny):
    text = (tiny / "dvc.yaml").read_text()
    (tiny / "dvc.yaml").write_text(text.replace("      - pipeline/spatial.py\n", ""))
    assert problems(tiny, tiny / "dvc.yaml") == [
        "dvc.yaml: stage 'run': add dep 'pipeline/spatial.py' "
        "(imported: stages.run -> pipeline.sim.env -> pipeline.sim.layout -> pipeline.spatial)"
    ]
    # --fix restores the list, the hand-written deps and the rest of the file untouched.
    assert fixed_text(tiny, tiny / "dvc.yaml") == text


def test_a_package_beyond_its_schema_is_listed_whole(tiny):
    stage = tiny / "stages/run.py"
    stage.write_text(stage.read_text() + "    from pipeline.gen import trial\n")
    assert problems(tiny, tiny / "dvc.yaml") == [
        "dvc.yaml: stage 'run': add dep 'pipeline/gen' (imported: stages.run -> pipeline.gen)",
        "dvc.yaml: stage 'run': remove dep 'pipeline/gen/config.py' ('pipeline/gen' covers it)",
    ]
    fixed = fixed_text(tiny, tiny / "dvc.yaml")
    assert "      - pipeline/gen\n      - pipeline/sim\n" in fixed and "gen/config.py" not in fixed


def test_an_unneeded_code_dep_is_reported(tiny):
    text = (tiny / "dvc.yaml").read_text()
    (tiny / "dvc.yaml").write_text(
        text.replace("      - stages/run.py\n", "      - stages/run.py\n      - pipeline/hoi\n")
    )
    assert problems(tiny, tiny / "dvc.yaml") == [
        "dvc.yaml: stage 'run': remove dep 'pipeline/hoi' (not imported by its cmd)"
    ]


def test_an_empty_init_is_left_out_until_it_has_content(tiny):
    init = tiny / "pipeline/gen/__init__.py"
    init.write_text("from pipeline.gen.config import GenConfig\n")
    assert problems(tiny, tiny / "dvc.yaml") == [
        "dvc.yaml: stage 'run': add dep 'pipeline/gen/__init__.py' (imported: stages.run -> pipeline.gen)"
    ]
