"""What every benchmark result records: the software and machine it ran on, written atomically."""

from __future__ import annotations

import platform
from pathlib import Path

from pipeline.artifacts.atomic import write_json_atomic


def environment() -> dict[str, str]:
    import mujoco
    import numpy as np

    return {"mujoco": mujoco.__version__, "numpy": np.__version__, "python": platform.python_version(),
            "machine": platform.machine()}  # fmt: skip


def write_result(path: str | Path, result: dict) -> Path:
    return write_json_atomic(path, result | environment())
