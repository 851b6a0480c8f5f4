"""DVCLive curves that survive a SIGKILL: DVCLive rewrites its summary and appends to its
curves in place, so a run killed mid-write leaves an empty or cut summary (DVCLive's resume then
fails to parse it) or a half line at the end of a curve. Opening for a resume repairs both first;
the trainer sets ``live.step`` itself, so nothing depends on the lost summary."""

from __future__ import annotations

import json
from pathlib import Path


def repair(live_dir: Path) -> None:
    """Drops unreadable JSON files and cuts a half-written last line from every ``.tsv``."""
    for path in live_dir.rglob("*.json"):
        try:
            json.loads(path.read_text(encoding="utf-8"))
        except (ValueError, UnicodeDecodeError):
            path.unlink()
    for path in live_dir.rglob("*.tsv"):
        data = path.read_bytes()
        if data and not data.endswith(b"\n"):
            path.write_bytes(data[: data.rfind(b"\n") + 1])


def open_live(live_dir: Path | None, resume: bool):
    """A ``dvclive.Live`` writing into ``live_dir`` (None: no curves), repaired before a resume."""
    if live_dir is None:
        return None
    from dvclive import Live

    if resume and live_dir.is_dir():
        repair(live_dir)
    return Live(str(live_dir), resume=resume, save_dvc_exp=False, dvcyaml=None, report=None)
