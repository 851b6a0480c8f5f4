"""Recompose params.yaml from conf/ exactly as DVC's Hydra integration does.

Usage: python scripts/compose_params.py [OVERRIDES...] [--output params.yaml] [--check]
``--check`` exits 1 (and writes nothing) when the file differs from the composition.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

from dvc.utils.hydra import compose_and_dump

ROOT = Path(__file__).resolve().parents[1]


def composed_text(overrides: list[str]) -> str:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "params.yaml"
        compose_and_dump(out, str(ROOT / "conf"), None, "config", str(ROOT), overrides)
        return out.read_text()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("overrides", nargs="*")
    parser.add_argument("--output", default=str(ROOT / "params.yaml"))
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args()
    text, path = composed_text(args.overrides), Path(args.output)
    if args.check:
        if not path.exists() or path.read_text() != text:
            print(f"{path}: out of date with conf/; run `make params`", file=sys.stderr)
            return 1
        return 0
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    tmp.replace(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
