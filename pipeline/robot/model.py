"""Locating the fetched G1 model and identifying it by hash."""

from __future__ import annotations

import json
from pathlib import Path

from pipeline.errors import HoiforgeError
from pipeline.paths import resolve
from pipeline.robot.config import RobotConfig


def model_dir(robot: RobotConfig) -> Path:
    return resolve(robot.model.dir)


def mjcf_path(robot: RobotConfig) -> Path:
    """Path of the robot MJCF; a clear error when the model was never fetched."""
    path = model_dir(robot) / robot.model.mjcf
    if not path.exists():
        raise HoiforgeError(f"{path}: robot model missing; fetch it with `make setup` (python scripts/fetch_g1.py)")
    return path


def model_files_hash(robot: RobotConfig) -> str:
    """SHA-256 over the model folder's files, recorded when it was fetched."""
    record = model_dir(robot) / "SOURCE.json"
    try:
        return json.loads(record.read_text())["files_sha256"]
    except (OSError, KeyError, json.JSONDecodeError) as exc:
        raise HoiforgeError(f"{record}: unreadable model record ({exc}); run `make setup`") from exc
