"""The Python API: numpy in and out, every function, and errors as Python exceptions."""

import json

import numpy as np
import pytest

import supershape
from conftest import volumetric_agreement


def test_fit_recovers_the_truth_and_reports_everything(noisy_cloud):
    points, truth = noisy_cloud
    f = supershape.fit(points)
    assert volumetric_agreement(f, truth) > 0.9
    assert f.posterior.shape == (1000,) and f.posterior.dtype == np.float64
    assert np.all((f.posterior >= 0) & (f.posterior <= 1))
    assert f.rotation.shape == (3, 3) and np.allclose(f.rotation @ f.rotation.T, np.eye(3), atol=1e-12)
    assert np.isclose(np.linalg.det(f.rotation), 1.0)
    assert f.points == 1000 and f.method == "ems" and f.seconds > 0
    doc = f.to_dict()
    assert doc["superquadrics"][0]["eps1"] == f.eps1 and doc["points"] == 1000
    assert f.unobserved_axes == () and np.all(f.observed_extent > 0.6)
    # The surface passes through the inliers: F ≈ 1 there.
    inside_outside = f.inside_outside(points[f.posterior > 0.5])
    assert np.median(np.abs(inside_outside - 1)) < 0.05


def test_methods_and_input_layouts_agree(noisy_cloud):
    points, _ = noisy_cloud
    reference = supershape.fit(points)
    # Fortran order, float32 and a list of lists are converted; the answer is the same fit.
    assert supershape.fit(np.asfortranarray(points)).to_dict()["superquadrics"] == reference.to_dict()["superquadrics"]
    assert supershape.fit(points.tolist()).eps1 == reference.eps1
    strided = np.repeat(points, 2, axis=0)[::2]
    assert supershape.fit(strided).eps1 == reference.eps1
    for method in ("radial", "lsq"):
        f = supershape.fit(points, method=method)
        assert f.method == method and np.all(f.posterior == 1)


def test_fit_many_equals_fits_one_by_one():
    clouds = [supershape.synth("outlier20", index=k, points=600, seed=4)[0] for k in range(6)]
    many = supershape.fit_many(clouds)
    for cloud, f in zip(clouds, many):
        one = supershape.fit(cloud)
        assert one.to_dict()["superquadrics"] == f.to_dict()["superquadrics"]
        assert np.array_equal(one.posterior, f.posterior)
    with pytest.raises(ValueError, match="cloud 1"):
        supershape.fit_many([clouds[0], np.zeros((0, 3))])


def test_ems_vector_and_euler_conventions(noisy_cloud):
    f = supershape.fit(noisy_cloud[0])
    x = f.x
    assert x.shape == (11,)
    assert np.array_equal(x[:2], [f.eps1, f.eps2]) and np.array_equal(x[2:5], f.scale) and np.array_equal(x[8:], f.translation)
    z, y, xr = x[5:8]
    rz = np.array([[np.cos(z), -np.sin(z), 0], [np.sin(z), np.cos(z), 0], [0, 0, 1]])
    ry = np.array([[np.cos(y), 0, np.sin(y)], [0, 1, 0], [-np.sin(y), 0, np.cos(y)]])
    rx = np.array([[1, 0, 0], [0, np.cos(xr), -np.sin(xr)], [0, np.sin(xr), np.cos(xr)]])
    assert np.allclose(rz @ ry @ rx, f.rotation, atol=1e-8)
    assert np.allclose(np.degrees(f.euler_zyx), f.euler_zyx_deg)
    assert -90 <= f.euler_zyx_deg[1] <= 90


def test_abstraction_of_a_cloud_and_of_a_mesh():
    a, b = (supershape.Superquadric(0.5, 0.5, np.array(s), np.eye(3), np.array(t)) for s, t in (([1, 1, 1], [0, 0, 0]), ([0.5, 0.5, 2], [2.5, 0, 0])))
    cloud = np.concatenate([supershape.sample(a, 3000, seed=1), supershape.sample(b, 3000, seed=2)])
    cloud = cloud[(a.inside_outside(cloud) > 0.999) & (b.inside_outside(cloud) > 0.999)]
    result = supershape.abstract(cloud)
    assert 2 <= len(result.parts) <= 4 and result.coverage > 0.9
    assert result.labels.shape == (len(cloud),) and result.labels.dtype == np.int64
    assert set(np.unique(result.labels)) <= set(range(-1, len(result.parts)))
    assert result.to_dict()["coverage"] == result.coverage
    v, f, _ = result.mesh(16)
    assert f.max() < len(v)
    vertices, faces, _ = supershape.mesh({"kind": "superellipsoid", "eps1": 0.3, "eps2": 0.3, "scale": [1, 1, 2]}, 48)
    # One superquadric's mesh is one part; Marching-Primitives when asked.
    on_mesh = supershape.abstract((vertices, faces), max_primitives=3)
    assert on_mesh.method == "one-part" and len(on_mesh.parts) == 1 and on_mesh.labels.size == 0
    marched = supershape.abstract((vertices, faces), method="marching", max_primitives=3)
    assert marched.method == "marching" and len(marched.parts) >= 1 and marched.labels.size == 0


def test_a_hollow_cloud_is_abstracted_with_a_subtracted_part():
    # A cup: a round-edged cylinder less a narrower one open at the top, sampled on its surface.
    body = supershape.Superquadric(0.1, 1.0, np.array([0.4, 0.4, 0.5]), np.eye(3), np.array([0.0, 0.0, 0.5]))
    hollow = supershape.Superquadric(0.1, 1.0, np.array([0.35, 0.35, 0.5]), np.eye(3), np.array([0.0, 0.0, 0.58]))
    outer, inner = supershape.sample(body, 6000, seed=1), supershape.sample(hollow, 6000, seed=2)
    cloud = np.concatenate([outer[hollow.inside_outside(outer) >= 1.0], inner[body.inside_outside(inner) < 1.0]])
    result = supershape.abstract(cloud)
    assert len(result.subtracted) == 1 and len(result.parts) >= 1, result.to_dict()
    assert len(result.to_dict()["subtracted"]) == 1
    assert result.labels.max() == len(result.parts), "the wall's points belong to the subtracted part"
    v, f, _ = result.mesh(32)
    edges = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    assert len({tuple(e) for e in edges.tolist()}) == len(edges), "closed and consistently oriented"
    # The carved mesh's volume is the cup's, not the full cylinder's.
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    volume = np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6
    full = supershape.measure(body.shape)["volume"]
    assert volume < 0.5 * full, (volume, full)


def test_meshes_are_arrays_other_tools_take():
    v, f, n = supershape.mesh({"kind": "supershape3d", "r1": "6,1,1,1", "r2": "4,2,2,2"}, 64)
    assert v.dtype == np.float64 and f.dtype == np.uint32 and n.shape == v.shape
    assert v.flags["C_CONTIGUOUS"] and f.flags["C_CONTIGUOUS"]
    assert np.allclose(np.linalg.norm(n, axis=1), 1)
    # Closed and consistently oriented: every edge is used twice, once in each direction.
    edges = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    directed = {tuple(e) for e in edges.tolist()}
    assert len(directed) == len(edges) and all((b, a) in directed for a, b in directed)
    # Divergence theorem volume against the closed form.
    shape = {"kind": "superellipsoid", "eps1": 0.7, "eps2": 1.3, "scale": [1, 2, 3]}
    v, f, _ = supershape.mesh(shape, 256)
    volume = np.sum(np.einsum("ij,ij->i", v[f[:, 0]], np.cross(v[f[:, 1]], v[f[:, 2]]))) / 6
    assert abs(volume / supershape.measure(shape)["volume"] - 1) < 1e-3


def test_curves_measures_codes_and_scenes():
    star = {"kind": "superformula", "m": 5, "n1": 2, "n2": 7, "n3": 7}
    xy = supershape.outline(star, 1000)
    assert xy.shape == (1000, 2)
    area = 0.5 * abs(np.dot(xy[:, 0], np.roll(xy[:, 1], -1)) - np.dot(xy[:, 1], np.roll(xy[:, 0], -1)))
    assert abs(area / supershape.measure(star)["area"] - 1) < 1e-3
    ellipse = supershape.measure({"kind": "superformula", "m": 4, "n1": 2, "n2": 2, "n3": 2, "a": 2, "b": 1})
    assert abs(ellipse["area"] - 2 * np.pi) < 1e-9
    code = supershape.encode(star)
    assert code.startswith("sf-") and len(code) < 40
    assert supershape.decode(code)["shape"] == supershape.describe(star)
    sq = supershape.Superquadric(0.4, 1.1, np.array([1.0, 2.0, 0.5]), np.eye(3), np.array([1.0, 0, 0]))
    back = supershape.decode(supershape.encode(sq, precision="precise"))["shape"]
    assert back["kind"] == "superellipsoid" and np.allclose(back["scale"], sq.scale, rtol=1e-6)
    scene = {"root": {"op": "difference", "children": [
        {"op": "shape", "kind": "superellipsoid", "eps1": 0.2, "eps2": 0.2},
        {"op": "shape", "kind": "superellipsoid", "eps1": 1, "eps2": 1, "scale": [0.6, 0.6, 2]},
    ]}}
    v, f, _ = supershape.scene_mesh(scene, 48)
    assert len(f) > 100
    assert supershape.scene_mesh(supershape.encode(scene), 48)[1].shape == f.shape


def test_files_round_trip(tmp_path, noisy_cloud):
    points, _ = noisy_cloud
    for ext in ("ply", "pcd", "xyz"):
        path = tmp_path / f"cloud.{ext}"
        supershape.write_points(path, points)
        back = supershape.read_points(path)
        assert back.shape == points.shape and np.allclose(back, points, rtol=1e-6, atol=1e-9), ext
    assert supershape.read_points(tmp_path / "cloud.ply", max_points=100).shape == (100, 3)
    v, f, _ = supershape.mesh({"kind": "superellipsoid", "eps1": 1, "eps2": 1}, 32)
    for ext in ("obj", "stl", "ply"):
        path = tmp_path / f"mesh.{ext}"
        supershape.write_mesh(path, v, f)
        assert supershape.read_points(path, sample=500).shape == (500, 3)


def test_queries_and_optimisation():
    a = {"kind": "superellipsoid", "eps1": 1, "eps2": 1}
    b = {"kind": "superellipsoid", "eps1": 1, "eps2": 1, "translation": [3, 0, 0]}
    p = supershape.proximity(a, b)
    assert abs(p["distance"] - 1) < 1e-9 and not p["intersecting"]
    assert np.allclose(p["normal"], [1, 0, 0]) and np.allclose(p["point_a"], [1, 0, 0])
    assert abs(supershape.time_of_impact(a, [1, 0, 0], b, [0, 0, 0], 10.0) - 1) < 1e-9
    assert supershape.time_of_impact(a, [0, 1, 0], b, [0, 0, 0], 10.0) is None
    best = supershape.optimize({"kind": "superellipse", "n": 3}, ["n=1..10"], maximize="compactness")
    assert abs(best["shape"]["n"] - 4.3937) < 1e-3


@pytest.mark.parametrize(
    "call, exception",
    [
        (lambda: supershape.fit(np.full((10, 3), np.nan)), ValueError),
        (lambda: supershape.fit(np.zeros((0, 3))), ValueError),
        (lambda: supershape.fit(np.zeros((10, 2))), ValueError),
        (lambda: supershape.fit(np.ones((50, 3))), ValueError),
        (lambda: supershape.fit(np.random.default_rng(0).normal(size=(100, 3)), method="magic"), ValueError),
        (lambda: supershape.fit(np.random.default_rng(0).normal(size=(100, 3)), outlier_ratio=1.5), ValueError),
        (lambda: supershape.mesh({"kind": "superellipse", "n": 2}), ValueError),
        (lambda: supershape.mesh({"kind": "superellipsoid", "eps1": 9, "eps2": 1}), ValueError),
        (lambda: supershape.mesh({"kind": "superellipsoid", "eps1": 1}), ValueError),
        (lambda: supershape.decode("sq-notacode"), ValueError),
        (lambda: supershape.read_points("/no/such/cloud.ply"), FileNotFoundError),
        (lambda: supershape.abstract(np.zeros((5, 3)), max_primitives=0), ValueError),
        (lambda: supershape.proximity({"kind": "superellipsoid", "eps1": 3, "eps2": 1}, {"kind": "superellipsoid", "eps1": 1, "eps2": 1}), ValueError),
        (lambda: supershape.optimize({"kind": "superellipse", "n": 3}, ["n=1..10"]), ValueError),
        (lambda: supershape.mesh(42), TypeError),
    ],
)
def test_bad_input_raises_with_one_line(call, exception):
    with pytest.raises(exception) as info:
        call()
    message = str(info.value)
    assert message and "\n" not in message and len(message) <= 200, message


def test_malformed_files_are_value_errors(tmp_path):
    path = tmp_path / "bad.ply"
    path.write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 10\nproperty float x\nend_header\n\x00")
    with pytest.raises(ValueError, match="bad.ply"):
        supershape.read_points(path)


def test_the_documented_examples_run():
    import doctest

    import supershape.datasets

    for module in (supershape, supershape.datasets):
        failures, _ = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
        assert failures == 0, module.__name__


def test_cpoint_curves():
    shape = {"kind": "cpoints", "cpoints": "0:3,1,4,4;180:5,1,4,4", "transition": "hermite"}
    m = supershape.measure(shape)
    assert m["closed"] and m["closing_scales"] == [1.0, 1.0]
    xy = supershape.outline(shape, 4000)
    area = 0.5 * abs(np.dot(xy[:, 0], np.roll(xy[:, 1], -1)) - np.dot(xy[:, 1], np.roll(xy[:, 0], -1)))
    assert abs(area / m["area"] - 1) < 1e-4
    code = supershape.encode(shape)
    assert code.startswith("cp-") and supershape.decode(code)["shape"] == supershape.describe(shape)
    with pytest.raises(ValueError, match="angles increase"):
        supershape.measure({"kind": "cpoints", "cpoints": "90:4,1,1,1;10:5,1,1,1"})


def test_function_pairs_and_sweeps():
    # The seed's cot/tan curve: its area in closed form, π(√2 − 1)/2 at n = 2.
    cot_tan = {"kind": "superformula", "m": 4, "n1": 2, "n2": 2, "n3": 2, "functions": "cot_tan"}
    assert abs(supershape.measure(cot_tan)["area"] - np.pi * (np.sqrt(2) - 1) / 2) < 1e-12
    jacobi = {"kind": "superformula", "m": 6, "n1": 1, "n2": 4, "n3": 4, "functions": "jacobi", "modulus": 0.9}
    code = supershape.encode(jacobi)
    assert code.startswith("sf-") and supershape.decode(code)["shape"] == supershape.describe(jacobi)
    with pytest.raises(ValueError, match="never closes"):
        supershape.measure({"kind": "superformula", "m": 4, "n1": 1, "n2": 1, "n3": 1, "functions": "polynomial",
                            "poly1": [1, 0, -0.5], "poly2": [0, 1]})
    # A sweep is a kind: a mesh whose volume is the measure's.
    sweep = {"kind": "sweep", "start": "8,1,4,4", "end": "8,3,4,4", "start_size": 0.6, "end_size": 0.4, "length": 4}
    v, f, _ = supershape.mesh(sweep, 96)
    volume = np.sum(np.einsum("ij,ij->i", v[f[:, 0]], np.cross(v[f[:, 1]], v[f[:, 2]]))) / 6
    assert abs(volume / supershape.measure(sweep)["volume"] - 1) < 5e-3
    assert supershape.encode(sweep).startswith("sw-")


def test_cpoint_sections():
    # A C-point curve as a product's cross-section: with a unit-circle profile the volume is 4A/3.
    section = {"kind": "cpoints", "cpoints": "0:3,2,4,4;180:5,2,7,7", "transition": "hermite"}
    area = supershape.measure(section)["area"]
    product = {"kind": "supershape3d", "r1": section, "r2": "4,2,2,2"}
    assert abs(supershape.measure(product)["volume"] - 4 * area / 3) < 1e-9
    code = supershape.encode(product)
    assert code.startswith("s3-") and supershape.decode(code)["shape"] == supershape.describe(product)
    with pytest.raises(ValueError, match="closed C-point curve"):
        supershape.measure({"kind": "supershape3d", "r1": dict(section, closure="open"), "r2": "4,2,2,2"})


def test_deformed_superellipsoids():
    # Tapering keeps the closed-form volume V0 + Kx·Ky·∫z²dV/a3²; bending keeps the volume.
    plain = {"kind": "superellipsoid", "eps1": 1, "eps2": 1, "scale": [1, 1, 2]}
    v0 = supershape.measure(plain)["volume"]
    bent = dict(plain, bend=0.3, bend_angle=45)
    assert abs(supershape.measure(bent)["volume"] / v0 - 1) < 1e-12
    tapered = dict(plain, taper_x=0.5, taper_y=0.5)
    # an ellipsoid's ∫z² dV = V0·a3²/5, so the tapered volume is V0·(1 + Kx·Ky/5)
    assert abs(supershape.measure(tapered)["volume"] / v0 - (1 + 0.25 * 0.2)) < 1e-12
    v, f, _ = supershape.mesh(dict(tapered, bend=0.4), 128)
    volume = np.sum(np.einsum("ij,ij->i", v[f[:, 0]], np.cross(v[f[:, 1]], v[f[:, 2]]))) / 6
    assert abs(volume / supershape.measure(tapered)["volume"] - 1) < 5e-3
    assert supershape.decode(supershape.encode(bent))["shape"] == supershape.describe(bent)
    with pytest.raises(ValueError, match="fold"):
        supershape.measure(dict(plain, bend=1.5))


def test_deformed_fit():
    # A bent cloud: area-uniform points on the description's surface.
    truth = {"kind": "superellipsoid", "eps1": 0.8, "eps2": 1, "scale": [0.5, 0.5, 2], "bend": 0.5, "bend_angle": 30}
    v = supershape.sample(truth, 2000, seed=1)
    f = supershape.fit(v, deform="auto")
    assert f.deformation is not None and abs(f.deformation["bend"] - 0.5) < 0.05, f.deformation
    # Its surface points are on the fitted surface: F ≈ 1 through the inverse deformation.
    assert np.median(np.abs(f.inside_outside(v) - 1.0)) < 0.02
    assert supershape.measure(f.shape)["volume"] > 0
    rigid = supershape.fit(v)
    assert rigid.deformation is None
    with pytest.raises(ValueError, match="deform"):
        supershape.fit(v, deform="sideways")


def test_a_ring_is_one_supertoroid_and_a_mesh_is_read_as_its_surface(tmp_path):
    v, f, _ = supershape.mesh({"kind": "supertoroid", "eps1": 1, "eps2": 1, "scale": [0.5, 0.5, 0.5], "a4": 4}, 64)
    result = supershape.abstract((v, f))
    assert len(result.parts) == 1 and result.parts[0].a4 is not None, result.to_dict()
    ring = result.parts[0]
    assert abs(ring.scale[0] * ring.a4 - 2.0) < 0.02 and abs(ring.scale[2] - 0.5) < 0.01
    assert np.abs(ring.inside_outside(v) - 1.0).max() < 0.05
    assert result.to_dict()["superquadrics"][0]["a4"] == ring.a4 and ring.shape["kind"] == "supertoroid"
    path = tmp_path / "ring.stl"
    supershape.write_mesh(path, v, f)
    # A mesh is a surface: 20 000 area-uniform samples of it, its vertices only when asked.
    assert supershape.read_points(path).shape == (20000, 3)
    assert supershape.read_points(path, vertices=True).shape[0] <= len(v)
    with pytest.raises(Exception):
        supershape.read_points(path, sample=10, vertices=True)
    # The single fit of the same ring: a supertoroid where asked, and where auto chooses.
    points = supershape.read_points(path)
    for model in ("supertoroid", "auto"):
        f = supershape.fit(points, model=model)
        assert f.a4 is not None and f.to_dict()["model"]["chosen"] == "supertoroid", model
        assert abs(f.scale[0] * f.a4 - 2.0) < 0.02 and f.posterior.shape == (len(points),)
    assert supershape.fit(points).a4 is None
    with pytest.raises(ValueError):
        supershape.fit(points, model="ring")
