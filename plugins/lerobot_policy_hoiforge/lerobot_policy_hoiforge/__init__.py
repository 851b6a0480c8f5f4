"""Registers hoiforge's LeRobot policy types (``--policy.type=flow`` / ``hoi_groot``).

The policies live in the repository (``pipeline/policy``); this package only makes them
importable from ``lerobot-train`` started anywhere, by putting the repository root (two folders
up from this package) on ``sys.path`` when ``pipeline`` is not importable already.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

if importlib.util.find_spec("pipeline") is None:
    sys.path.insert(0, str(Path(__file__).resolve().parents[3]))

from pipeline.policy.factory import register

register()
