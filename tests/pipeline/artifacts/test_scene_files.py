"""The episode's scene is self-contained: files attached, no path of the writing machine."""

import re
import shutil
import struct

import mujoco
import numpy as np
import pytest

from pipeline.artifacts.episode import Episode, EpisodeMeta
from pipeline.artifacts.mcap_episode import extract_scene, read_episode, read_scene, write_episode
from pipeline.artifacts.scene_files import compile_scene, pack_scene
from pipeline.paths import PROJECT_ROOT
from tests.conftest import copy_project, run_in


def stl(scale: float = 1.0) -> bytes:
    """A tetrahedron as binary STL (what MuJoCo reads), ``scale`` along x."""
    v = [(0, 0, 0), (0, 1, 0), (scale, 0, 0), (0, 0, 1)]
    faces = [(0, 1, 2), (0, 2, 3), (0, 3, 1), (2, 1, 3)]
    body = b"".join(struct.pack("<12fH", 0, 0, 0, *v[a], *v[b], *v[c], 0) for a, b, c in faces)
    return b"\0" * 80 + struct.pack("<I", len(faces)) + body


TETRA = stl()


def scene_xml(a: str, b: str, c: str, meshdir: str) -> str:
    return f"""<mujoco model="m">
  <compiler angle="radian" meshdir="{meshdir}"/>
  <!-- kept as written -->
  <asset>
    <mesh name="a" file="{a}"/>
    <mesh name="b" file="{b}" scale="2 2 2"/>
    <mesh name="c" file="{c}"/>
  </asset>
  <worldbody>
    <body name="x"><freejoint/><geom type="mesh" mesh="a"/><geom type="mesh" mesh="b"/></body>
    <body name="y" pos="1 0 0"><geom type="mesh" mesh="c"/></body>
  </worldbody>
</mujoco>"""


def checkout(root, scale: float = 1.0):
    """A folder holding the meshes, as a checkout of the project would."""
    (root / "meshes").mkdir(parents=True)
    (root / "other").mkdir()
    (root / "meshes" / "part.stl").write_bytes(TETRA)
    (root / "other" / "part.stl").write_bytes(stl(scale))
    (root / "meshes" / "rel.stl").write_bytes(TETRA)
    return scene_xml(str(root / "meshes" / "part.stl"), str(root / "other" / "part.stl"), "rel.stl",
                     str(root / "meshes"))  # fmt: skip


def test_pack_scene_attaches_files_under_relative_names(tmp_path):
    xml, files = pack_scene(checkout(tmp_path / "a", scale=3.0))
    assert str(tmp_path) not in xml and "meshdir" not in xml
    assert "<!-- kept as written -->" in xml and 'scale="2 2 2"' in xml
    # two different files with one name do not collide; the same bytes are stored once per name
    first, other, rel = files
    assert (first, rel) == ("assets/part.stl", "assets/rel.stl")
    assert other.startswith("assets/part-") and other.endswith(".stl") and files[other] != TETRA
    assert files["assets/part.stl"] == TETRA and files["assets/rel.stl"] == TETRA
    model = compile_scene(xml, files)
    assert model.nmesh == 3
    # packing a packed scene (an episode read back and written again) changes nothing
    assert pack_scene(xml, files) == (xml, files)


def test_pack_scene_names_a_missing_file(tmp_path):
    with pytest.raises(ValueError, match=r"mesh file 'gone.stl' not found"):
        pack_scene(scene_xml("gone.stl", "gone.stl", "gone.stl", str(tmp_path)))


def test_episode_bytes_do_not_depend_on_the_folder(tmp_path):
    meta = EpisodeMeta(task="t", seed=1, config={"sim": {"physics_hz": 500}})
    paths = []
    for name in ("one", "two/deeper"):
        path = tmp_path / name / "episode.mcap"
        write_episode(path, Episode(meta=meta, mjcf=checkout(tmp_path / name / "project")))
        paths.append(path)
    assert paths[0].read_bytes() == paths[1].read_bytes()
    shutil.rmtree(tmp_path / "one" / "project")  # nothing on disk is needed to read it back
    got = read_episode(paths[0])
    assert set(got.mjcf_files) == {"assets/part.stl", "assets/rel.stl"}
    again = tmp_path / "again.mcap"
    write_episode(again, got)  # a read episode writes the same scene again
    assert read_scene(again) == read_scene(paths[0])


@pytest.fixture(scope="module")
def two_checkouts(tmp_path_factory):
    """scene_check (smoke) run in two copies of the project, each with its own artifacts."""
    out = []
    for name in ("first", "second/nested"):
        project = copy_project(tmp_path_factory.mktemp("eco") / name)
        proc = run_in(project, "python", "-m", "stages.scene_check", "task=box_lift", "profile=smoke",
                      f"artifacts_root={project / 'artifacts'}", check=True)  # fmt: skip
        out.append((project, proc))
    return out


def _episode(project):
    return project / "artifacts" / "box_lift" / "scene_check" / "episodes" / "episode_000000.mcap"


def test_identical_runs_in_two_checkouts_write_identical_episodes(two_checkouts):
    (a, _), (b, _) = two_checkouts
    data = _episode(a).read_bytes()
    assert str(a).encode() not in data and str(PROJECT_ROOT).encode() not in data
    assert data == _episode(b).read_bytes()


def test_scene_compiles_from_the_mcap_alone(two_checkouts, tmp_path, scenes):
    (project, _), _ = two_checkouts
    alone = tmp_path / "elsewhere"
    alone.mkdir()
    shutil.copy(_episode(project), alone / "episode.mcap")
    shutil.rmtree(project)  # the checkout that wrote it is gone
    scene_path = extract_scene(alone / "episode.mcap", alone / "scene")
    model = mujoco.MjModel.from_xml_path(str(scene_path))
    _, scene = scenes("box_lift")
    # the model of the scene's XML as written on this machine, meshes read from their paths
    ref = mujoco.MjModel.from_xml_string(scene.xml)
    assert (model.nq, model.nv, model.nu, model.nbody, model.ngeom, model.nmesh) == (
        ref.nq, ref.nv, ref.nu, ref.nbody, ref.ngeom, ref.nmesh)  # fmt: skip
    assert np.array_equal(model.mesh_vertnum, ref.mesh_vertnum)
    assert np.array_equal(model.mesh_vert, ref.mesh_vert)
    d, dref = mujoco.MjData(model), mujoco.MjData(ref)
    d.qpos[:] = dref.qpos[:] = scene.home_qpos
    for _ in range(50):  # the same physics, bit for bit
        mujoco.mj_step(model, d)
        mujoco.mj_step(ref, dref)
    assert np.array_equal(d.qpos, dref.qpos)
    # MuJoCo's XML writer keeps 6 significant digits: close to the built model, not equal
    assert np.allclose(model.dof_armature, scene.model.dof_armature, rtol=1e-5, atol=0)


def test_a_stage_prints_its_progress_bar_and_one_line(two_checkouts):
    (_, proc), _ = two_checkouts
    lines = [line for line in proc.stdout.splitlines() if line.strip()]
    assert lines == ["scene_check box_lift: 1/1 stood"], proc.stdout
    # stderr holds the tqdm bar only (its carriage-return updates)
    bar = [line for line in re.split(r"[\r\n]", proc.stderr) if line.strip()]
    assert bar and all(line.startswith("scene_check box_lift: ") for line in bar), proc.stderr
