"""Collision geoms of a compiled MuJoCo model as convex polytopes in their own geom frame.

Every geom the fitter handles goes through one representation, a convex polytope (triangles
plus face planes), so primitives and task meshes are fitted by the same code. That is exact for
meshes: MuJoCo collides a mesh as its convex hull. Curved primitives are tessellated; the chord
error (how far the true shape pokes out of its polytope) is measured from the primitive's
support function and added to the margin by the fitter.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import mujoco
import numpy as np
import trimesh

G = mujoco.mjtGeom
# 24 segments put the chord error of a 9 cm radius (the torso capsule) at 0.8 mm.
SEGMENTS = 24


@dataclass
class ConvexShape:
    """A convex polytope: triangles plus their planes ``normals @ x <= offsets``."""

    vertices: np.ndarray  # (V, 3)
    faces: np.ndarray  # (F, 3), counter-clockwise seen from outside
    normals: np.ndarray  # (F, 3) outward unit normals
    offsets: np.ndarray  # (F,)
    chord: float  # how far the true shape pokes out of the polytope, m


def is_collision_geom(model: mujoco.MjModel, g: int) -> bool:
    """MuJoCo considers a geom for contacts only when it has a contype or conaffinity bit."""
    return bool(model.geom_contype[g] or model.geom_conaffinity[g])


def mesh_shape(vertices: np.ndarray, faces: np.ndarray | None = None) -> ConvexShape:
    """Convex hull of a mesh (or of a point set when ``faces`` is None)."""
    mesh = trimesh.Trimesh(vertices, faces if faces is not None else np.zeros((0, 3), int), process=True)
    return _polytope(mesh.convex_hull, 0.0)


def primitive_shape(geom_type: int, size) -> ConvexShape:
    """Polytope of a MuJoCo primitive (``mjtGeom`` type, MuJoCo half-sizes)."""
    size = np.asarray(size, float)
    if geom_type == G.mjGEOM_BOX:
        mesh = trimesh.creation.box(extents=2.0 * size[:3])
    elif geom_type == G.mjGEOM_SPHERE:
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=size[0])
    elif geom_type == G.mjGEOM_ELLIPSOID:
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
        mesh.apply_scale(size[:3])
    elif geom_type == G.mjGEOM_CAPSULE:
        mesh = trimesh.creation.capsule(height=2.0 * size[1], radius=size[0], count=[SEGMENTS, SEGMENTS])
    elif geom_type == G.mjGEOM_CYLINDER:
        mesh = trimesh.creation.cylinder(radius=size[0], height=2.0 * size[1], sections=SEGMENTS)
    else:
        raise ValueError(f"geom type {G(geom_type).name} has no sphere model")
    hull = mesh.convex_hull  # also orients every face outward
    normals = np.asarray(hull.face_normals, float)
    offsets = np.einsum("fj,fj->f", normals, hull.triangles[:, 0])
    chord = max(0.0, float(np.max(_support(geom_type, size, normals) - offsets)))
    return _polytope(hull, chord)


def geom_shape(model: mujoco.MjModel, g: int) -> ConvexShape:
    """The polytope of geom ``g`` in its geom frame."""
    t = model.geom_type[g]
    if t != G.mjGEOM_MESH:
        return primitive_shape(t, model.geom_size[g])
    mid = model.geom_dataid[g]
    v0, nv = model.mesh_vertadr[mid], model.mesh_vertnum[mid]
    f0, nf = model.mesh_faceadr[mid], model.mesh_facenum[mid]
    return mesh_shape(model.mesh_vert[v0 : v0 + nv], model.mesh_face[f0 : f0 + nf])


def shape_key(shape: ConvexShape) -> str:
    """Hash of a polytope (what determines its fitted spheres, up to the settings)."""
    h = hashlib.sha256(np.round(shape.vertices, 7).tobytes() + shape.faces.tobytes())
    h.update(f"{shape.chord:.7f}".encode())
    return h.hexdigest()[:20]


def geom_pose(model: mujoco.MjModel, g: int) -> tuple[np.ndarray, np.ndarray]:
    """Position and rotation matrix of geom ``g`` in its body frame."""
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, model.geom_quat[g])
    return model.geom_pos[g].copy(), mat.reshape(3, 3)


def _polytope(hull: trimesh.Trimesh, chord: float) -> ConvexShape:
    normals = np.asarray(hull.face_normals, float)
    offsets = np.einsum("fj,fj->f", normals, hull.triangles[:, 0])
    return ConvexShape(np.asarray(hull.vertices, float), np.asarray(hull.faces, np.int64), normals, offsets, chord)


def _support(geom_type: int, size: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Support function of the exact primitive along unit directions ``n`` (F, 3)."""
    if geom_type == G.mjGEOM_BOX:
        return np.abs(n) @ size[:3]
    if geom_type == G.mjGEOM_SPHERE:
        return np.full(len(n), size[0])
    if geom_type == G.mjGEOM_ELLIPSOID:
        return np.linalg.norm(n * size[:3], axis=1)
    if geom_type == G.mjGEOM_CAPSULE:
        return size[0] + size[1] * np.abs(n[:, 2])
    return size[0] * np.linalg.norm(n[:, :2], axis=1) + size[1] * np.abs(n[:, 2])  # cylinder
