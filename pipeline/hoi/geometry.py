"""Object geometry in the object's body frame: signed distance fields and surface samples.

A task object is a union of geoms (``tasks/*.yaml``). Primitives get analytic SDFs (box,
sphere, capsule, cylinder; an ellipsoid is meshed); meshes (and ellipsoids) use an exact
brute-force point-to-triangle distance with a generalized-winding-number sign, in numpy
(trimesh's own proximity queries need ``rtree``, which the project does not ship). The SDF is
invariant to vertex and face order, which makes the BPS built on it invariant too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pipeline.hoi.rotation import quat_to_matrix
from pipeline.spatial import euler_deg_quat
from pipeline.task.schema import GeomSpec, TaskConfig


@dataclass
class Primitive:
    """One geom: ``kind`` box | sphere | capsule | cylinder | mesh, placed by ``pos``/``rot``."""

    kind: str
    size: np.ndarray  # MuJoCo half-sizes
    pos: np.ndarray  # [3] in the body frame
    rot: np.ndarray  # [3, 3] geom-to-body
    vertices: np.ndarray | None = None  # mesh only, geom frame
    faces: np.ndarray | None = None

    def sdf_local(self, p: np.ndarray) -> np.ndarray:
        """Signed distance of geom-frame points [M, 3] (negative inside)."""
        s = self.size
        if self.kind == "box":
            q = np.abs(p) - s
            return np.linalg.norm(np.maximum(q, 0.0), axis=1) + np.minimum(q.max(axis=1), 0.0)
        if self.kind == "sphere":
            return np.linalg.norm(p, axis=1) - s[0]
        if self.kind == "capsule":
            z = np.clip(p[:, 2], -s[1], s[1])
            return np.linalg.norm(p - np.stack([0 * z, 0 * z, z], axis=1), axis=1) - s[0]
        if self.kind == "cylinder":
            d = np.stack([np.linalg.norm(p[:, :2], axis=1) - s[0], np.abs(p[:, 2]) - s[1]], axis=1)
            return np.minimum(d.max(axis=1), 0.0) + np.linalg.norm(np.maximum(d, 0.0), axis=1)
        return mesh_sdf(self.vertices, self.faces, p)


@dataclass
class ObjectShape:
    """A rigid object as a union of primitives in its body frame."""

    primitives: list[Primitive]

    def sdf(self, points: np.ndarray) -> np.ndarray:
        """Signed distance [M] of body-frame points [M, 3] (union = min over geoms)."""
        points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        return np.min([g.sdf_local((points - g.pos) @ g.rot) for g in self.primitives], axis=0)

    def sdf_world(self, points: np.ndarray, pos: np.ndarray, rot: np.ndarray) -> np.ndarray:
        """Signed distance of world points [M, 3] to the object at pose (pos [3], rot [3, 3])."""
        return self.sdf((np.asarray(points).reshape(-1, 3) - pos) @ rot)

    @property
    def radius(self) -> float:
        """Bounding radius around the body origin (m)."""
        return max(float(np.linalg.norm(g.pos) + np.linalg.norm(g.size)) for g in self.primitives)


def object_shape(task: TaskConfig, body: str) -> ObjectShape:
    """The collision geoms of body ``body`` (an object, a fixture or a fixture's child body)."""
    from pipeline.paths import TASKS_DIR

    for entity in [*task.objects, *task.fixtures]:
        owners = [(entity.name, entity.geoms), *((b.name, b.geoms) for b in entity.bodies)]
        for name, geoms in owners:
            if name == body:
                prims = [_primitive(g, TASKS_DIR) for g in geoms if g.collide]
                if not prims:
                    raise ValueError(f"tasks/{task.name}.yaml: body '{body}' has no collision geoms")
                return ObjectShape(prims)
    raise ValueError(f"tasks/{task.name}.yaml: no object or body named '{body}'")


def object_body_of(task: TaskConfig) -> str:
    """The interaction object of a task: the first skill's object, else the first object."""
    if task.skills:
        return task.skills[0].object
    if task.objects:
        return task.objects[0].name
    raise ValueError(f"tasks/{task.name}.yaml: no skills and no objects: no interaction object")


def _primitive(g: GeomSpec, tasks_dir) -> Primitive:
    rot = quat_to_matrix(euler_deg_quat(g.euler_deg))
    pos, size = np.asarray(g.pos, dtype=np.float64), np.asarray(g.size, dtype=np.float64)
    if g.type in ("box", "sphere", "capsule", "cylinder"):
        return Primitive(g.type, size, pos, rot)
    import trimesh

    if g.type == "ellipsoid":
        mesh = trimesh.creation.icosphere(subdivisions=3)
        mesh.apply_scale(size)
    else:
        mesh = trimesh.load(tasks_dir / g.mesh, force="mesh")
    return Primitive("mesh", size, pos, rot, np.asarray(mesh.vertices), np.asarray(mesh.faces))


def mesh_sdf(vertices: np.ndarray, faces: np.ndarray, points: np.ndarray, chunk: int = 256) -> np.ndarray:
    """Exact signed distance of points [M, 3] to a closed triangle mesh (negative inside)."""
    tri = np.asarray(vertices, dtype=np.float64)[np.asarray(faces)]  # [F, 3, 3]
    out = np.empty(len(points))
    for s in range(0, len(points), chunk):
        p = points[s : s + chunk]
        d = np.sqrt(_point_triangle_sq(p[:, None, :], tri[None]).min(axis=1))
        out[s : s + chunk] = np.where(_winding(p, tri) > 0.5, -d, d)
    return out


def _winding(p: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """Generalized winding number [M] (Jacobson et al. 2013): ~1 inside, ~0 outside."""
    a, b, c = (tri[None, :, k, :] - p[:, None, :] for k in range(3))
    la, lb, lc = (np.linalg.norm(v, axis=-1) for v in (a, b, c))
    det = np.einsum("mfi,mfi->mf", a, np.cross(b, c))
    dots = (la * lb * lc + np.einsum("mfi,mfi->mf", a, b) * lc + np.einsum("mfi,mfi->mf", b, c) * la
            + np.einsum("mfi,mfi->mf", c, a) * lb)  # fmt: skip
    return np.abs(np.arctan2(det, dots).sum(axis=1) / (2.0 * np.pi))


def _point_triangle_sq(p: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """Squared distance from points to triangles (broadcast [..., 3] against [..., 3, 3]).

    Projects onto the plane, and when the projection falls outside, onto the nearest edge.
    """
    a, b, c = tri[..., 0, :], tri[..., 1, :], tri[..., 2, :]
    n = np.cross(b - a, c - a)
    n2 = np.maximum(np.sum(n * n, axis=-1, keepdims=True), 1e-30)
    proj = p - np.sum((p - a) * n, axis=-1, keepdims=True) / n2 * n
    inside = np.ones(proj.shape[:-1], dtype=bool)
    for u, v in ((a, b), (b, c), (c, a)):
        inside &= np.sum(np.cross(v - u, proj - u) * n, axis=-1) >= 0
    plane = np.sum((p - proj) ** 2, axis=-1)
    edges = np.min([_segment_sq(p, u, v) for u, v in ((a, b), (b, c), (c, a))], axis=0)
    return np.where(inside, plane, edges)


def _segment_sq(p, u, v):
    d = v - u
    s = np.clip(np.sum((p - u) * d, axis=-1) / np.maximum(np.sum(d * d, axis=-1), 1e-30), 0.0, 1.0)
    return np.sum((p - u - s[..., None] * d) ** 2, axis=-1)
