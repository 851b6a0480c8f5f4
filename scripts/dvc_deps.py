"""Keep each dvc.yaml stage's code deps equal to what its command imports from the repo.

A stage's command (``python -m stages.NAME`` or ``python scripts/NAME.py``) is followed through
its imports (``import``/``from`` statements anywhere in a module, lazy ones included, except
under ``if TYPE_CHECKING:``) to every module under ``pipeline/``, ``stages/`` and ``scripts/``
that can run. A file directly under ``pipeline/``, ``stages/`` or ``scripts/`` is listed as that
file; a subpackage of ``pipeline/`` as its folder (``pipeline/control``), except one the stage
reaches only through its config schema (``config.py``, ``__init__.py``), which lists just those
files, so that a stage reading the root schema does not re-run when, say, generation code
changes. Empty ``__init__.py`` files run nothing and are left out (DVC warns about empty deps).
Deps outside those folders (``assets/g1``, upstream artifacts) are written by hand, left alone.

Usage: python scripts/dvc_deps.py [--check | --fix] [--dvc-yaml dvc.yaml]
``--check`` (default) prints one line per missing or unneeded dep and exits 1 if there is any;
``--fix`` rewrites the code deps of every stage in place (hand-written deps kept, after them).
"""

from __future__ import annotations

import argparse
import ast
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
CODE_ROOTS = ("pipeline", "stages", "scripts")
COMMAND = re.compile(r"\bpython3?\s+(?:-m\s+([\w.]+)|([\w./]+\.py))")


@dataclass
class StageDeps:
    """What one stage's code deps should be, and why each is needed."""

    name: str
    required: dict[str, list[str]] = field(default_factory=dict)  # dep -> import chain
    listed: list[str] = field(default_factory=list)

    def missing(self) -> list[str]:
        return [d for d in self.required if not any(covers(x, d) for x in self.listed)]

    def unneeded(self) -> list[str]:
        code = [d for d in self.listed if is_code(d)]
        return [d for d in code if not any(covers(d, r) for r in self.required)]


def is_code(dep: str) -> bool:
    return dep.split("/", 1)[0] in CODE_ROOTS


def covers(listed: str, needed: str) -> bool:
    """A listed dep covers a needed one when it is that path or a folder above it."""
    return needed == listed or needed.startswith(listed.rstrip("/") + "/")


def module_file(root: Path, module: str) -> Path | None:
    """The file of a repo module (``pipeline.control`` -> pipeline/control/__init__.py)."""
    parts = module.split(".")
    if parts[0] not in CODE_ROOTS:
        return None
    base = root.joinpath(*parts)
    if (base / "__init__.py").is_file():
        return base / "__init__.py"
    if base.with_suffix(".py").is_file():
        return base.with_suffix(".py")
    return None


def module_name(root: Path, path: Path) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _runtime_nodes(tree: ast.AST):
    """Every node of a module except what sits under ``if TYPE_CHECKING:``."""
    stack = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            stack.extend(node.orelse)
            continue
        yield node
        stack.extend(ast.iter_child_nodes(node))


def imported_modules(root: Path, path: Path) -> set[str]:
    """Repo modules that importing ``path`` may execute (parents of each import included)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    name = module_name(root, path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()
    for node in _runtime_nodes(tree):
        targets: list[str] = []
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                base_name = ".".join([*base, node.module] if node.module else base)
            else:
                base_name = node.module or ""
            targets = [base_name] + [f"{base_name}.{alias.name}" for alias in node.names]
        for target in targets:
            parts = target.split(".")
            for i in range(1, len(parts) + 1):
                found.add(".".join(parts[:i]))
    return {m for m in found if module_file(root, m) is not None}


def entry_module(root: Path, cmd: str) -> tuple[str, bool] | None:
    """The repo module a stage command runs and whether it runs with ``-m`` (None: no module)."""
    match = COMMAND.search(cmd)
    if not match:
        return None
    if match.group(1):
        return match.group(1), True
    return module_name(root, root / match.group(2)), False


SCHEMA_FILES = ("__init__.py", "config.py")


def deps_of(root: Path, files: list[Path]) -> list[str]:
    """The dvc.yaml deps that cover a stage's module files (see the module docstring)."""
    by_package: dict[str, list[Path]] = {}
    deps = set()
    for path in files:
        if path.name == "__init__.py" and not path.read_text().strip():
            continue  # runs nothing; the check asks for it once it has content
        rel = path.relative_to(root)
        if rel.parts[0] == "pipeline" and len(rel.parts) > 2:
            by_package.setdefault(f"pipeline/{rel.parts[1]}", []).append(rel)
        else:
            deps.add(rel.as_posix())
    for package, rels in by_package.items():
        if all(len(r.parts) == 3 and r.name in SCHEMA_FILES for r in rels):
            deps.update(r.as_posix() for r in rels)
        else:
            deps.add(package)
    return sorted(deps)


def required_deps(root: Path, cmd: str) -> dict[str, list[str]]:
    """Each code dep a command needs, with the import chain that first reaches it."""
    found = entry_module(root, cmd)
    if found is None:
        return {}
    entry, with_m = found
    chains: dict[str, list[str]] = {}
    queue = [entry]
    # A module run with -m imports its packages' __init__ first; a script run by path does not.
    parts = entry.split(".") if with_m else [entry]
    for i in range(1, len(parts)):
        if module_file(root, ".".join(parts[:i])) is not None:
            chains.setdefault(".".join(parts[:i]), [".".join(parts[:i])])
            queue.append(".".join(parts[:i]))
    chains.setdefault(entry, [entry])
    seen: set[str] = set()
    while queue:
        module = queue.pop(0)
        if module in seen:
            continue
        seen.add(module)
        path = module_file(root, module)
        if path is None:
            continue
        for child in sorted(imported_modules(root, path)):
            if child not in chains:
                chains[child] = [*chains[module], child]
                queue.append(child)
    files = {module_file(root, m): m for m in sorted(chains, key=lambda m: (len(chains[m]), m))}
    files.pop(None, None)
    deps: dict[str, list[str]] = {}
    for dep in deps_of(root, list(files)):
        # The shortest chain to a module the dep covers says why it is needed.
        why = next(m for p, m in files.items() if covers(dep, p.relative_to(root).as_posix()))
        deps[dep] = chains[why]
    return deps


def analyse(root: Path, dvc_yaml: Path) -> list[StageDeps]:
    stages = (yaml.safe_load(dvc_yaml.read_text()) or {}).get("stages", {})
    result = []
    for name, stage in stages.items():
        listed = [d if isinstance(d, str) else next(iter(d)) for d in stage.get("deps", [])]
        result.append(StageDeps(name, required_deps(root, stage.get("cmd", "")), listed))
    return result


def problems(root: Path, dvc_yaml: Path) -> list[str]:
    """One line per dep to add or remove, naming the stage and the import chain."""
    lines = []
    for stage in analyse(root, dvc_yaml):
        for dep in stage.missing():
            chain = " -> ".join(stage.required[dep])
            lines.append(f"{dvc_yaml.name}: stage '{stage.name}': add dep '{dep}' (imported: {chain})")
        for dep in stage.unneeded():
            wider = next((r for r in stage.required if covers(r, dep)), None)
            empty = dep.endswith("__init__.py") and (root / dep).is_file() and not (root / dep).read_text().strip()
            why = f"'{wider}' covers it" if wider else "empty" if empty else "not imported by its cmd"
            lines.append(f"{dvc_yaml.name}: stage '{stage.name}': remove dep '{dep}' ({why})")
    return lines


def fixed_text(root: Path, dvc_yaml: Path) -> str:
    """dvc.yaml with every stage's code deps replaced by the required ones (others kept)."""
    text = dvc_yaml.read_text()
    lines = text.splitlines(keepends=True)
    by_name = {s.name: s for s in analyse(root, dvc_yaml)}
    out: list[str] = []
    stage = None
    i = 0
    while i < len(lines):
        line = lines[i]
        header = re.match(r"^  ([\w-]+):\s*$", line)
        if header:
            stage = by_name.get(header.group(1))
        deps_line = re.match(r"^(\s+)deps:\s*$", line)
        if stage is not None and deps_line and stage.required:
            out.append(line)
            indent = len(deps_line.group(1))
            i += 1
            kept: list[str] = []
            item_indent = None
            while i < len(lines):
                item = lines[i]
                stripped = item.strip()
                current = len(item) - len(item.lstrip())
                if stripped and current <= indent:
                    break
                if item_indent is None and stripped.startswith("- "):
                    item_indent = current
                value = stripped[2:].strip() if stripped.startswith("- ") else None
                if value is None or not is_code(value.rstrip(":")):
                    kept.append(item)
                i += 1
            pad = " " * (item_indent if item_indent is not None else indent + 2)
            out.extend(f"{pad}- {dep}\n" for dep in stage.required)
            out.extend(kept)
            continue
        out.append(line)
        i += 1
    return "".join(out)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="report and exit 1 on a problem (default)")
    mode.add_argument("--fix", action="store_true", help="rewrite the code deps in place")
    parser.add_argument("--dvc-yaml", default=str(ROOT / "dvc.yaml"))
    args = parser.parse_args()
    dvc_yaml = Path(args.dvc_yaml)
    if args.fix:
        text = fixed_text(ROOT, dvc_yaml)
        tmp = dvc_yaml.with_name(f".{dvc_yaml.name}.tmp")
        tmp.write_text(text)
        tmp.replace(dvc_yaml)
        return 0
    found = problems(ROOT, dvc_yaml)
    for line in found:
        print(line, file=sys.stderr)
    if found:
        print("fix: python scripts/dvc_deps.py --fix", file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
