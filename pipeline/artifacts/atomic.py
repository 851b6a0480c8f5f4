"""Atomic writes: an artifact is either absent, the old version, or complete.

DVC hashes whatever sits at an output path, and an interrupted stage must not leave a
half-written file that a later ``dvc repro`` takes for a finished one. Everything is written
to a hidden temporary sibling (same directory, hence same filesystem, so ``rename`` is atomic)
and renamed over the target only when the writer finished without an exception.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from pipeline.artifacts.errors import ArtifactError


def temp_sibling(path: Path, tag: str = "tmp") -> Path:
    """The hidden temporary name used next to ``path``: ``.NAME.<tag>-<pid>``."""
    return path.with_name(f".{path.name}.{tag}-{os.getpid()}")


def remove_path(path: Path) -> None:
    """Removes a file, link or directory tree at ``path``; nothing there is fine."""
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path, ignore_errors=True)
    else:
        with contextlib.suppress(FileNotFoundError):
            path.unlink()


def _fsync_file(path: Path) -> None:
    with open(path, "rb") as f:
        os.fsync(f.fileno())


def _fsync_dir(path: Path) -> None:
    # Makes the rename itself durable; some filesystems refuse O_RDONLY on dirs: best effort.
    with contextlib.suppress(OSError):
        fd = os.open(path, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def _commit(tmp: Path, path: Path) -> None:
    """Moves the finished ``tmp`` to ``path``, replacing whatever was there."""
    if tmp.is_file():
        _fsync_file(tmp)
    old_is_dir = path.is_dir() and not path.is_symlink()
    if old_is_dir or (tmp.is_dir() and os.path.lexists(path)):
        # rename(2) cannot replace a non-empty directory, nor a file by a directory: move the
        # old one aside first. In between, nothing is at `path` for an instant; a partial
        # result never is.
        aside = temp_sibling(path, "old")
        remove_path(aside)
        os.replace(path, aside)
        try:
            os.replace(tmp, path)
        except BaseException:
            os.replace(aside, path)
            raise
        remove_path(aside)
    else:
        os.replace(tmp, path)
    _fsync_dir(path.parent)


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yields a temporary path to write a file or directory to, then moves it to ``path``.

    The temporary path is a hidden sibling (``.NAME.tmp-<pid>``) that does not exist yet; the
    caller creates a file or a directory there. On normal exit it replaces ``path`` (a file or
    a whole directory); on an exception it is removed and ``path`` is left untouched.
    Parent directories are created.

    Example:
        >>> with atomic_path("artifacts/x/episode.mcap") as tmp:
        ...     write_mcap(tmp)

    Raises:
        ArtifactError: When the caller created nothing at the temporary path.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = temp_sibling(target)
    remove_path(tmp)  # a leftover from a killed run whose pid was recycled
    try:
        yield tmp
        if not os.path.lexists(tmp):
            raise ArtifactError(target, "writer finished but produced nothing")
        _commit(tmp, target)
    except BaseException:
        remove_path(tmp)
        raise


def json_default(obj: Any) -> Any:
    """``json.dumps`` hook that converts numpy values (and paths) to plain JSON types."""
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, os.PathLike):
        return os.fspath(obj)
    raise TypeError(f"object of type {type(obj).__name__} is not JSON serializable")


def dumps_json(obj: Any, *, allow_nan: bool = False) -> str:
    """The project's canonical JSON text: indent 2, sorted keys, trailing newline.

    NaN and infinity are refused by default: they are not JSON and most readers reject them.
    """
    text = json.dumps(obj, indent=2, sort_keys=True, default=json_default, allow_nan=allow_nan)
    return text + "\n"


def write_text_atomic(path: str | os.PathLike[str], text: str, encoding: str = "utf-8") -> Path:
    """Writes ``text`` to ``path`` atomically. Returns ``path`` as a ``Path``."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding=encoding)
    return Path(path)


def write_json_atomic(path: str | os.PathLike[str], obj: Any, *, allow_nan: bool = False) -> Path:
    """Writes ``obj`` as canonical JSON (see :func:`dumps_json`) to ``path`` atomically.

    numpy scalars and arrays are converted to Python numbers and lists. The text is built
    before anything touches the disk, so an unserialisable object leaves no file behind.
    """
    return write_text_atomic(path, dumps_json(obj, allow_nan=allow_nan))
