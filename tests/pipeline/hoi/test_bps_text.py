import numpy as np
import trimesh

from pipeline.hoi.bps import basis_points, bps_encode
from pipeline.hoi.geometry import ObjectShape, Primitive, mesh_sdf
from pipeline.hoi.text import CachedEncoder, HashingEncoder, MiniLMEncoder, make_text_encoder


def _mesh_shape(vertices, faces) -> ObjectShape:
    return ObjectShape([Primitive("mesh", np.ones(3), np.zeros(3), np.eye(3), vertices, faces)])


def test_bps_invariant_to_vertex_and_face_order():
    mesh = trimesh.creation.icosphere(subdivisions=2, radius=0.2)
    mesh.apply_scale([1.0, 0.6, 0.4])
    v, f = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    rng = np.random.default_rng(0)
    perm = rng.permutation(len(v))
    inv = np.argsort(perm)
    v2, f2 = v[perm], inv[f][rng.permutation(len(f))]
    basis = basis_points(1024, 0.5, seed=0)
    a, b = bps_encode(_mesh_shape(v, f), basis), bps_encode(_mesh_shape(v2, f2), basis)
    assert a.shape == (1024,)
    np.testing.assert_allclose(a, b, atol=1e-7)


def test_mesh_sdf_matches_analytic_box():
    box = trimesh.creation.box([0.3, 0.25, 0.2])
    p = np.random.default_rng(1).uniform(-0.3, 0.3, (500, 3))
    analytic = Primitive("box", np.array([0.15, 0.125, 0.1]), np.zeros(3), np.eye(3)).sdf_local(p)
    np.testing.assert_allclose(mesh_sdf(box.vertices, box.faces, p), analytic, atol=1e-9)


def test_basis_points_fixed_and_in_ball():
    a, b = basis_points(1024, 0.6, 3), basis_points(1024, 0.6, 3)
    np.testing.assert_array_equal(a, b)
    assert np.linalg.norm(a, axis=1).max() <= 0.6


def test_hashing_encoder_deterministic_and_cached():
    enc = CachedEncoder(HashingEncoder(32))
    a = enc.encode(["Lift the box.", "Press red button."])
    assert a.shape == (2, 32) and np.allclose(np.linalg.norm(a, axis=1), 1.0)
    np.testing.assert_array_equal(HashingEncoder(32).encode(["Lift the box."])[0], a[0])
    assert set(enc.cache) == {"Lift the box.", "Press red button."}


def test_minilm_encoder_loads_offline_once():
    enc = make_text_encoder("minilm", 384)
    e = enc.encode(["Lift the box from the table.", "Pick up the box on the table.", "Press red button."])
    assert e.shape == (3, 384) and isinstance(enc.inner, MiniLMEncoder)
    assert e[0] @ e[1] > e[0] @ e[2]  # paraphrases are closer than different tasks
