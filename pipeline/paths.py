"""Where the project lives on disk. Relative paths in configs resolve against PROJECT_ROOT."""

from __future__ import annotations

from pathlib import Path

PROJECT_ROOT = Path(__file__).resolve().parents[1]
CONF_DIR = PROJECT_ROOT / "conf"
TASKS_DIR = PROJECT_ROOT / "tasks"


def resolve(path: str | Path) -> Path:
    """Resolve a config path against the project root (absolute paths pass through)."""
    p = Path(path)
    return p if p.is_absolute() else PROJECT_ROOT / p


def portable(path: str | Path) -> str:
    """How an artifact records a file it read: relative to the project root when inside it
    (so the record does not depend on where the project lives), else as given."""
    p = Path(path)
    try:
        return p.relative_to(PROJECT_ROOT).as_posix()
    except ValueError:
        return str(p)
