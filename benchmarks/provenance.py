"""Which code a benchmark result was measured on: the commit, and a content fingerprint.

The fingerprint hashes the benchmark script and every project module it imports, transitively
(``import`` statements anywhere in a file, function-level lazy imports included, and dotted
module names in string constants, as lazy registries name them), found by parsing the files
with ``ast``: nothing is imported to compute it. It depends on file contents only, so a result
stays fresh across commits that do not touch the code it times, and a change reverted later
makes it fresh again. ``tests/test_benchmarks.py`` compares it with each committed result.
"""

from __future__ import annotations

import ast
import hashlib
import re
import shlex
import subprocess
import sys
from functools import cache
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("pipeline", "stages", "benchmarks")  # the project's own top-level packages
# Bookkeeping that writes results but times nothing: editing it leaves results fresh.
UNTIMED = ("benchmarks/provenance.py", "benchmarks/report.py")
_DOTTED = re.compile(rf"^(?:{'|'.join(PACKAGES)})(?:\.\w+)+$")


def module_file(name: str, root: Path = ROOT) -> Path | None:
    """The file of project module ``name`` (a package's ``__init__.py``), or None."""
    if name.split(".")[0] not in PACKAGES:
        return None
    base = root.joinpath(*name.split("."))
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    return None


def _package(path: Path, root: Path) -> list[str]:
    """The package a file's relative imports start from (a package's own, for ``__init__``)."""
    return list(path.relative_to(root).parts[:-1])


def _imports(path: Path, root: Path) -> tuple[str, ...]:
    """Module names ``path`` may import: its import statements (relative ones resolved), each
    ``from X import Y`` as both ``X`` and ``X.Y``, and dotted project names in strings."""
    return _parse(path.read_text(encoding="utf-8"), tuple(_package(path, root)))


@cache
def _parse(text: str, pkg: tuple[str, ...]) -> tuple[str, ...]:
    tree = ast.parse(text)
    out: list[str] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = list(pkg[: len(pkg) - node.level + 1])
                mod = ".".join([*base, *(node.module.split(".") if node.module else [])])
            else:
                mod = node.module or ""
            out.append(mod)
            out += [f"{mod}.{a.name}" for a in node.names]
        elif isinstance(node, ast.Constant) and isinstance(node.value, str) and _DOTTED.match(node.value):
            out.append(node.value)
    return tuple(out)


def code_files(script: str | Path, root: Path = ROOT) -> list[Path]:
    """``script`` and the project files it imports, transitively (parent packages included:
    importing ``a.b.c`` runs ``a/__init__.py`` and ``a/b/__init__.py``), sorted."""
    script = Path(script).resolve()
    seen: set[Path] = set()
    todo = [script]
    while todo:
        path = todo.pop()
        if path in seen:
            continue
        seen.add(path)
        for name in _imports(path, root):
            parts = name.split(".")
            for i in range(1, len(parts) + 1):
                found = module_file(".".join(parts[:i]), root)
                if found is not None and found not in seen:
                    todo.append(found)
    return sorted(p for p in seen if p.relative_to(root).as_posix() not in UNTIMED)


def fingerprint(script: str | Path, root: Path = ROOT) -> str:
    """sha256 over the paths (relative to ``root``) and contents of ``code_files(script)``."""
    h = hashlib.sha256()
    for path in code_files(script, root):
        h.update(path.relative_to(root).as_posix().encode() + b"\0")
        h.update(path.read_bytes() + b"\0")
    return h.hexdigest()


def file_hashes(script: str | Path, root: Path = ROOT) -> dict[str, str]:
    """Per file of ``code_files(script)``: a short content hash (names what changed)."""
    files = code_files(script, root)
    return {p.relative_to(root).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()[:16] for p in files}


def changed_files(recorded: dict[str, str], script: str | Path, root: Path = ROOT) -> list[str]:
    """Files added, removed or edited since ``recorded`` (a result's ``file_hashes``)."""
    now = file_hashes(script, root)
    return sorted(f for f in set(now) | set(recorded) if now.get(f) != recorded.get(f))


def _git(*args: str) -> str | None:
    try:
        proc = subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.SubprocessError):
        return None
    return proc.stdout.strip() if proc.returncode == 0 else None


def provenance(script: str | Path, argv: list[str] | None = None) -> dict:
    """What a result records about its code: the benchmark (path relative to the project), the
    command that wrote it, the commit, the timed files that differed from it (uncommitted
    edits), and the fingerprint."""
    script = Path(script).resolve()
    hashes = file_hashes(script)
    files = list(hashes)
    dirty = _git("status", "--porcelain", "--", *files)
    argv = list(sys.argv[1:] if argv is None else argv)
    rel = script.relative_to(ROOT).as_posix()
    return {
        "benchmark": rel,
        "command": shlex.join(["python", rel, *argv]),  # quoted: a shell can run it again
        "commit": _git("rev-parse", "HEAD"),
        "uncommitted": sorted(line[3:] for line in dirty.splitlines()) if dirty else [],
        "code_files": len(files),
        "fingerprint": fingerprint(script),
        "file_hashes": hashes,
    }
