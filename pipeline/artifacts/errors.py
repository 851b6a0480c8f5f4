"""Errors raised for unreadable, malformed or missing artifacts.

Every message is one line that starts with the offending path, so a failing stage prints
exactly which file to look at (``artifacts/box_lift/x/episode.mcap: truncated MCAP``).
"""

from __future__ import annotations

import os
from pathlib import Path

from pipeline.errors import HoiforgeError


def display_path(path: str | os.PathLike[str]) -> str:
    """Returns ``path`` relative to the working directory when it lies under it.

    Stages run from the repository root, so relative paths read like the ``dvc.yaml`` entries.
    """
    p = Path(path)
    if p.is_absolute():
        try:
            return str(p.relative_to(Path.cwd()))
        except ValueError:
            return str(p)
    return str(p)


class ArtifactError(HoiforgeError):
    """An artifact cannot be read or written as the artifact contract requires.

    Attributes:
        path: The artifact's path.
        reason: What is wrong with it (one line).
    """

    def __init__(self, path: str | os.PathLike[str], reason: str):
        self.path = Path(path)
        # Collapse any newline a wrapped library message carries: the contract is one line.
        self.reason = " ".join(str(reason).split())
        super().__init__(f"{display_path(path)}: {self.reason}")


class MissingArtifactError(ArtifactError):
    """An input artifact does not exist (its producing stage has not run)."""


def require_file(path: str | os.PathLike[str], what: str) -> Path:
    """Checks that an input artifact file exists.

    Args:
        path: The file a stage is about to read.
        what: A short description of the artifact, e.g. ``"MCAP episode"``.

    Returns:
        ``path`` as a ``Path``.

    Raises:
        MissingArtifactError: When there is no file at ``path``.
    """
    p = Path(path)
    if not p.is_file():
        raise MissingArtifactError(
            p, f"missing input artifact ({what}); run the stage that produces it (dvc repro)"
        )
    return p


def require_dir(path: str | os.PathLike[str], what: str) -> Path:
    """Like :func:`require_file`, for an artifact that is a directory."""
    p = Path(path)
    if not p.is_dir():
        raise MissingArtifactError(
            p, f"missing input artifact ({what}); run the stage that produces it (dvc repro)"
        )
    return p
