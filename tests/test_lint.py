"""The code base is ruff-clean (lint and format), as configured in pyproject.toml."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from pipeline.paths import PROJECT_ROOT

RUFF = str(Path(sys.executable).parent / "ruff")


def test_ruff_check_and_format():
    for args in (["check", "."], ["format", "--check", "."]):
        proc = subprocess.run([RUFF, *args], cwd=PROJECT_ROOT, capture_output=True, text=True)
        assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
