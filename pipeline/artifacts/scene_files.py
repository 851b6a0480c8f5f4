"""The scene an episode carries, self-contained: ``scene.xml`` plus every file it references.

A scene built on this machine names its meshes by absolute path (the decimated mesh cache,
the fetched robot model), which compiles nowhere else and puts the checkout's location into
the episode's bytes. :func:`pack_scene` reads each referenced file (meshes, height fields,
skins, textures) and renames it ``assets/<file name>``, a path relative to ``scene.xml``; the
MCAP stores the files as attachments of those names. The scene then compiles from the MCAP
alone, with :func:`compile_scene` (in memory) or from the files :func:`write_scene` extracts.
Only the ``file`` attributes (and the compiler's asset folders, now meaningless) change: the
rest of the XML is kept byte for byte.
"""

from __future__ import annotations

import hashlib
import html
import os
import re
import xml.etree.ElementTree as ET
from pathlib import Path, PurePosixPath
from typing import Any

ASSET_DIR = "assets"
"""Folder, relative to ``scene.xml``, of the files the scene references."""

# Which compiler folder a relative file of each element resolves against (MuJoCo's rules).
_FOLDER = {"mesh": "meshdir", "hfield": "meshdir", "skin": "meshdir", "texture": "texturedir"}
_FILE_ATTR = re.compile(r'(<(mesh|hfield|skin|texture)\b[^>]*?\sfile=")([^"]*)(")', re.S)
_COMPILER_DIRS = re.compile(r'(<compiler\b[^>]*?)\s(?:meshdir|texturedir|assetdir)="[^"]*"', re.S)


def _compiler_dirs(xml: str) -> dict[str, str]:
    try:
        root = ET.fromstring(xml)
    except ET.ParseError as e:
        raise ValueError(f"scene.xml is not XML ({e})") from None
    dirs: dict[str, str] = {}
    for compiler in root.iter("compiler"):
        asset = compiler.get("assetdir")
        for key in ("meshdir", "texturedir"):
            value = compiler.get(key, asset)
            if value is not None:
                dirs[key] = value
    return dirs


def _unique(name: str, data: bytes, files: dict[str, bytes]) -> str:
    """``assets/<name>``, or with a content hash when another file already has that name."""
    path = f"{ASSET_DIR}/{name}"
    if path not in files or files[path] == data:
        return path
    p = PurePosixPath(name)
    return f"{ASSET_DIR}/{p.stem}-{hashlib.sha256(data).hexdigest()[:8]}{p.suffix}"


def pack_scene(xml: str, known: dict[str, bytes] | None = None) -> tuple[str, dict[str, bytes]]:
    """The scene with every referenced file renamed ``assets/<name>``, and those files' bytes.

    Args:
        xml: MJCF text, with files named by absolute path or relative to the compiler's
            ``meshdir``/``texturedir``/``assetdir`` (itself absolute or relative to the
            working directory).
        known: Files already packed (an episode read back): a ``file`` attribute that is a
            key here takes these bytes and keeps its name.

    Returns:
        (xml, files): the portable XML and its files by name, in order of reference.

    Raises:
        ValueError: The XML does not parse or a referenced file does not exist.
    """
    known = known or {}
    matches = list(_FILE_ATTR.finditer(xml))
    if not matches:
        return xml, {}
    dirs = _compiler_dirs(xml)
    files: dict[str, bytes] = {}
    renamed: dict[str, str] = {}  # file attribute as written -> its name in the episode

    def new_name(tag: str, raw: str) -> str:
        if raw in renamed:
            return renamed[raw]
        value = html.unescape(raw)
        if value in known:
            name, data = value, known[value]
        else:
            path = Path(value)
            if not path.is_absolute():
                path = Path(dirs.get(_FOLDER[tag], "")) / path
            if not path.is_file():
                raise ValueError(f"scene.xml: {tag} file {value!r} not found ({path})")
            data = path.read_bytes()
            name = _unique(path.name, data, files)
        files[name] = data
        renamed[raw] = name
        return name

    def sub(m: re.Match[str]) -> str:
        return m.group(1) + html.escape(new_name(m.group(2), m.group(3)), quote=True) + m.group(4)

    out = _FILE_ATTR.sub(sub, xml)
    while _COMPILER_DIRS.search(out):  # folders of files that are now beside scene.xml
        out = _COMPILER_DIRS.sub(r"\1", out)
    return out, files


def compile_scene(xml: str, files: dict[str, bytes]) -> Any:
    """The ``mujoco.MjModel`` of a packed scene, in memory (no file is read from disk)."""
    import mujoco  # lazy: the artifact readers need no simulator

    return mujoco.MjModel.from_xml_string(xml, dict(files))


def write_scene(folder: str | os.PathLike[str], xml: str, files: dict[str, bytes]) -> Path:
    """Writes ``scene.xml`` and its files under ``folder``; returns the path of ``scene.xml``.

    ``mujoco.MjModel.from_xml_path`` (or MuJoCo's ``simulate``) then opens it there.
    """
    folder = Path(folder)
    for name, data in files.items():
        target = folder / name
        if not target.resolve().is_relative_to(folder.resolve()):
            raise ValueError(f"scene file name {name!r} leaves the scene folder")
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(data)
    scene = folder / "scene.xml"
    scene.parent.mkdir(parents=True, exist_ok=True)
    scene.write_text(xml, encoding="utf-8")
    return scene
