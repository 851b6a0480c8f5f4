"""``skills.json``: the annotation of a source demo (schema version 1.0).

.. code-block:: text

    {"schema_version": "1.0", "task": str, "episode": str, "rate_hz": float, "frames": int,
     "skills": [{"name", "end_effectors": [str], "object": str,
                 "approach_start": int, "contact_onset": int, "release": int,
                 "frame_range": [start, end], "automatic": {boundary: bool},
                 "stance_in_object": [x, y, yaw],  # pelvis in the object's planar frame
                 "ee_poses_in_object": {ee: [[x, y, z, qw, qx, qy, qz], ...]},  # per frame
                 "ee_poses_in_start_frame": {ee: [...]},  # object frame at approach_start
                 "ee_targets_in_start_frame": {ee: [...]}}],  # commanded poses, same frame
     "dag": {"nodes": [str], "edges": [[before, after]], "groups": [[str]], "order": [str]},
     "object_motion": {object: [[onset, offset], ...]},
     "object_fixture_contact": {"object|fixture": [[onset, offset], ...]}}

Frames index the episode's ``/state/qpos`` stream (the MCAP state rate).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from pipeline.artifacts.atomic import write_json_atomic
from pipeline.artifacts.errors import ArtifactError, require_file

SKILLS_SCHEMA_VERSION = "1.0"
REQUIRED = ("schema_version", "task", "skills", "dag")


def write_skills(path: str | Path, doc: dict[str, Any]) -> Path:
    return write_json_atomic(path, {"schema_version": SKILLS_SCHEMA_VERSION, **doc})


def read_skills(path: str | Path) -> dict[str, Any]:
    path = require_file(path, "skills.json from annotate_skills")
    try:
        doc = json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise ArtifactError(path, f"not valid JSON ({exc.msg} at line {exc.lineno})") from None
    missing = [k for k in REQUIRED if k not in doc]
    if missing:
        raise ArtifactError(path, f"not a skills file (missing {', '.join(missing)})")
    if doc["schema_version"] != SKILLS_SCHEMA_VERSION:
        raise ArtifactError(path, f"unsupported skills schema_version {doc['schema_version']!r}")
    return doc
