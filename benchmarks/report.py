"""What every benchmark result records: the software and machine it ran on, and the code it
timed (``provenance``: commit and content fingerprint), written atomically."""

from __future__ import annotations

import platform
import sys
from pathlib import Path

from benchmarks.provenance import provenance
from pipeline.artifacts.atomic import write_json_atomic


def environment() -> dict[str, str]:
    import mujoco
    import numpy as np

    return {"mujoco": mujoco.__version__, "numpy": np.__version__, "python": platform.python_version(),
            "machine": platform.machine()}  # fmt: skip


def write_result(path: str | Path, result: dict, script: str | Path | None = None) -> Path:
    """Write ``result`` with the environment and the provenance of ``script`` (default: the
    running ``__main__`` file, i.e. the benchmark itself)."""
    script = script or sys.modules["__main__"].__file__
    return write_json_atomic(path, result | environment() | {"provenance": provenance(script)})
