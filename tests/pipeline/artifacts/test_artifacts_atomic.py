"""Atomic writes and artifact errors."""

import json
from pathlib import Path

import numpy as np
import pytest

from pipeline.artifacts.atomic import atomic_path, write_json_atomic, write_text_atomic
from pipeline.artifacts.errors import ArtifactError, MissingArtifactError, require_file


class Boom(Exception):
    pass


def _entries(d: Path) -> list[str]:
    return sorted(p.name for p in d.iterdir())


def test_file_written_and_no_temp_left(tmp_path):
    target = tmp_path / "a" / "b" / "out.txt"  # parents are created
    with atomic_path(target) as tmp:
        assert tmp.parent == target.parent
        assert tmp.name.startswith(".out.txt.tmp-")
        assert not tmp.exists()
        tmp.write_text("hello")
        assert not target.exists()  # nothing visible before success
    assert target.read_text() == "hello"
    assert _entries(target.parent) == ["out.txt"]


def test_exception_leaves_nothing(tmp_path):
    target = tmp_path / "out.bin"
    with pytest.raises(Boom), atomic_path(target) as tmp:
        tmp.write_bytes(b"partial")
        raise Boom
    assert _entries(tmp_path) == []


def test_exception_keeps_previous_version(tmp_path):
    target = write_text_atomic(tmp_path / "out.txt", "old")
    with pytest.raises(Boom), atomic_path(target) as tmp:
        tmp.write_text("new, half")
        raise Boom
    assert target.read_text() == "old"
    assert _entries(tmp_path) == ["out.txt"]
    write_text_atomic(target, "new")
    assert target.read_text() == "new"


def test_directory_replace_and_failure(tmp_path):
    target = tmp_path / "dataset"
    for version in ("v1", "v2"):
        with atomic_path(target) as tmp:
            (tmp / "sub").mkdir(parents=True)
            (tmp / "sub" / "f.txt").write_text(version)
        assert (target / "sub" / "f.txt").read_text() == version
        assert _entries(tmp_path) == ["dataset"]
    with pytest.raises(Boom), atomic_path(target) as tmp:
        tmp.mkdir()
        (tmp / "half").write_text("x")
        raise Boom
    assert (target / "sub" / "f.txt").read_text() == "v2"
    assert _entries(target) == ["sub"]
    assert _entries(tmp_path) == ["dataset"]


def test_writer_that_creates_nothing_is_an_error(tmp_path):
    with pytest.raises(ArtifactError, match="produced nothing"), atomic_path(tmp_path / "x"):
        pass
    assert _entries(tmp_path) == []


def test_write_json_atomic_format_and_numpy(tmp_path):
    obj = {"b": np.float64(0.1), "a": np.arange(3), "c": {"z": np.int64(7), "y": np.bool_(True)}}
    path = write_json_atomic(tmp_path / "m.json", obj)
    text = path.read_text()
    assert text.endswith("}\n")
    assert text.index('"a"') < text.index('"b"') < text.index('"c"')  # sorted keys
    assert text.splitlines()[1].startswith('  "a"')  # indent 2
    assert json.loads(text) == {"a": [0, 1, 2], "b": 0.1, "c": {"y": True, "z": 7}}


def test_write_json_atomic_refuses_nan_and_writes_nothing(tmp_path):
    with pytest.raises(ValueError):
        write_json_atomic(tmp_path / "m.json", {"x": float("nan")})
    assert _entries(tmp_path) == []


def test_require_file_message(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "artifacts").mkdir()
    with pytest.raises(MissingArtifactError) as info:
        require_file(tmp_path / "artifacts" / "ep.mcap", "MCAP episode")
    msg = str(info.value)
    assert isinstance(info.value, ArtifactError)
    assert "\n" not in msg
    assert msg.startswith("artifacts/ep.mcap: missing input artifact (MCAP episode)")
    assert "dvc repro" in msg
    (tmp_path / "artifacts" / "ep.mcap").write_bytes(b"")
    assert require_file("artifacts/ep.mcap", "MCAP episode") == Path("artifacts/ep.mcap")


def test_artifact_error_is_one_line():
    err = ArtifactError("x/y.mcap", "bad\nthing  here")
    assert str(err) == "x/y.mcap: bad thing here"
    assert err.path == Path("x/y.mcap")
