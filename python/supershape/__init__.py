"""Superquadrics and Gielis supershapes: recovery from point clouds, shape abstraction, meshes,
exact measures, shape codes, CSG scenes, queries between shapes and parameter optimisation.

numpy in, numpy out. Every call runs in Rust with the GIL released; bad input raises
``ValueError`` (``FileNotFoundError`` / ``OSError`` for files) with the CLI's one-line message.

Conventions (docs/ARCHITECTURE.md of the repository): the superellipsoid
F = (|x/a1|^(2/eps2) + |y/a2|^(2/eps2))^(eps2/eps1) + |z/a3|^(2/eps1), F < 1 inside; a pose maps
shape to world, p_world = R @ p_shape + t; Euler angles are intrinsic ZYX, R = Rz @ Ry @ Rx.

>>> import numpy as np, supershape
>>> points, truth, _ = supershape.synth("noise", index=0, points=1000, seed=1)
>>> fit = supershape.fit(points)
>>> round(float(fit.eps1), 1) == round(truth.eps1, 1) or fit.inlier_ratio > 0.9
True
>>> vertices, faces, normals = supershape.mesh(fit, resolution=32)
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native

__version__: str = _native.__version__

__all__ = [
    "Superquadric",
    "Fit",
    "Abstraction",
    "fit",
    "fit_many",
    "abstract",
    "mesh",
    "outline",
    "scene_mesh",
    "measure",
    "describe",
    "encode",
    "decode",
    "sample",
    "synth",
    "read_points",
    "write_points",
    "write_mesh",
    "proximity",
    "time_of_impact",
    "optimize",
]

Shape = Union["Superquadric", Mapping[str, Any], str]
"""A shape: a :class:`Superquadric` (or :class:`Fit`), a shape description dict
(``{"kind": "superformula", "m": 5, "n1": 2, ...}``, ARCHITECTURE.md §5), its JSON text, or a
shape code (``"sq-..."``)."""

MeshArrays = Tuple[np.ndarray, np.ndarray, np.ndarray]
"""(vertices N×3 float64, faces M×3 uint32, unit vertex normals N×3 float64); triangles wind
counter-clockwise seen from outside. trimesh, pyvista and Open3D take them as they are."""


def _cloud(points: Any, name: str = "points") -> np.ndarray:
    """An N×3 C-contiguous float64 view of ``points`` (no copy when it already is one)."""
    array = np.ascontiguousarray(points, dtype=np.float64)
    if array.ndim != 2 or array.shape[1] != 3:
        raise ValueError(f"{name} must be an N×3 array, got shape {array.shape}")
    return array


def _shape_text(shape: Shape) -> str:
    if isinstance(shape, Superquadric):
        return json.dumps(shape.shape)
    if isinstance(shape, Mapping):
        return json.dumps(dict(shape))
    if isinstance(shape, str):
        return shape
    raise TypeError(f"a shape is a Superquadric, a description dict, JSON text or a code, not {type(shape).__name__}")


@dataclass(frozen=True)
class Superquadric:
    """A posed superellipsoid: exponents, semi-axes, and the pose p_world = R @ p + t.

    >>> sq = Superquadric(0.5, 1.0, np.array([1.0, 2.0, 3.0]), np.eye(3), np.zeros(3))
    >>> float(sq.inside_outside([[0.0, 0.0, 0.0]])[0])
    0.0
    """

    eps1: float
    """North–south exponent (along the shape's z axis)."""
    eps2: float
    """East–west exponent (in the shape's xy plane)."""
    scale: np.ndarray
    """Semi-axes (a1, a2, a3)."""
    rotation: np.ndarray
    """R, 3×3: the shape's axes are its columns in world coordinates."""
    translation: np.ndarray
    """t: the centre in world coordinates."""
    inlier_ratio: float = 1.0
    """Share of the input points this superquadric explains (fits and abstraction parts)."""
    residual: float = 0.0
    """RMS radial distance of those points, world units."""
    deformation: Optional[Dict[str, Any]] = None
    """A tapered and/or bent superquadric: ``{"taper": [Kx, Ky], "bend": k, "bend_angle":
    degrees}`` (ARCHITECTURE.md §3); ``None`` when rigid."""
    a4: Optional[float] = None
    """A supertoroid (a ring, a tyre): its ring offset a4 > 1, the ring's radius a1·a4 along x
    (ARCHITECTURE.md §3); ``None`` for a superellipsoid."""

    @classmethod
    def from_entry(cls, entry: Mapping[str, Any]) -> "Superquadric":
        """The superquadric of one entry of a fit document's ``superquadrics``."""
        return cls(
            float(entry["eps1"]),
            float(entry["eps2"]),
            np.array(entry["scale"], dtype=np.float64),
            np.array(entry["rotation"], dtype=np.float64),
            np.array(entry["translation"], dtype=np.float64),
            float(entry.get("inlier_ratio", 1.0)),
            float(entry.get("residual", 0.0)),
            entry.get("deformation"),
            None if entry.get("a4") is None else float(entry["a4"]),
        )

    @property
    def euler_zyx_deg(self) -> np.ndarray:
        """Intrinsic ZYX Euler angles [z, y, x] in degrees (R = Rz @ Ry @ Rx), canonical:
        angles in (-180, 180], y in [-90, 90]."""
        return np.array(_native.euler_zyx_deg(self.rotation.tolist()))

    @property
    def euler_zyx(self) -> np.ndarray:
        """The same angles in radians (EMS's ``euler``)."""
        return np.radians(self.euler_zyx_deg)

    @property
    def x(self) -> np.ndarray:
        """EMS's parameter vector: [eps1, eps2, a1, a2, a3, z, y, x (radians), t1, t2, t3]."""
        return np.concatenate([[self.eps1, self.eps2], self.scale, self.euler_zyx, self.translation])

    @property
    def shape(self) -> Dict[str, Any]:
        """The shape description (what :func:`mesh`, :func:`measure`, :func:`encode` take)."""
        shape = {
            "kind": "superellipsoid" if self.a4 is None else "supertoroid",
            "eps1": self.eps1,
            "eps2": self.eps2,
            "scale": self.scale.tolist(),
            "translation": self.translation.tolist(),
            "rotation": self.rotation.tolist(),
        }
        if self.a4 is not None:
            shape["a4"] = self.a4
        if self.deformation is not None:
            d = self.deformation
            shape.update(taper_x=d["taper"][0], taper_y=d["taper"][1], bend=d["bend"], bend_angle=d["bend_angle"])
        return shape

    def inside_outside(self, points: Any) -> np.ndarray:
        """F at each world point: < 1 inside, 1 on the surface, > 1 outside (through the
        inverse deformation for a tapered or bent superquadric)."""
        local = (_cloud(points) - self.translation) @ self.rotation
        if self.deformation is not None:
            local = self._undeform(local)
        x, y, z = np.abs(local / self.scale).T
        xy = x ** (2.0 / self.eps2) + y ** (2.0 / self.eps2)
        if self.a4 is not None:
            return np.abs(xy ** (self.eps2 / 2.0) - self.a4) ** (2.0 / self.eps1) + z ** (2.0 / self.eps1)
        return xy ** (self.eps2 / self.eps1) + z ** (2.0 / self.eps1)

    def _undeform(self, local: np.ndarray) -> np.ndarray:
        """The inverse bend, then the inverse taper, of shape-frame points (ARCHITECTURE.md §3)."""
        d = self.deformation
        x, y, z = local.T.copy()
        k = float(d["bend"])
        if k > 0.0:
            a = np.radians(float(d["bend_angle"]))
            c, s = np.cos(a), np.sin(a)
            big_u, v, w = c * x + s * y, -s * x + c * y, z
            du, dw = 1.0 - k * big_u, k * w
            u = (2.0 * big_u - k * (big_u * big_u + w * w)) / (1.0 + np.hypot(du, dw))
            z = np.arctan2(dw, du) / k
            x, y = c * u - s * v, s * u + c * v
        a3 = self.scale[2]
        kx, ky = d["taper"]
        return np.stack([x / (1.0 + kx * z / a3), y / (1.0 + ky * z / a3), z], axis=1)

    def mesh(self, resolution: int = 64) -> MeshArrays:
        """A watertight mesh: see :func:`mesh`."""
        return mesh(self, resolution)

    def to_dict(self) -> Dict[str, Any]:
        """The fit-document entry (``eps1``, ``eps2``, ``scale``, ``rotation`` rows, ``translation``,
        ``inlier_ratio``, ``residual``)."""
        return {
            "eps1": self.eps1,
            "eps2": self.eps2,
            "scale": self.scale.tolist(),
            "rotation": self.rotation.tolist(),
            "translation": self.translation.tolist(),
            "inlier_ratio": self.inlier_ratio,
            "residual": self.residual,
            **({"deformation": self.deformation} if self.deformation is not None else {}),
            **({"a4": self.a4} if self.a4 is not None else {}),
        }


@dataclass(frozen=True)
class Fit(Superquadric):
    """One recovered superquadric with what the fit measured (see :func:`fit`)."""

    posterior: np.ndarray = field(default_factory=lambda: np.zeros(0))
    """Per input point, the posterior probability that it is an inlier (1 for lsq/radial)."""
    observed_extent: np.ndarray = field(default_factory=lambda: np.ones(3))
    """Per semi-axis, the share of the solid's extent the inliers span (a partial view leaves
    an axis below 0.6)."""
    unobserved_axes: Tuple[int, ...] = ()
    """Semi-axes (0, 1, 2) whose size is extrapolated, not measured."""
    method: str = "ems"
    points: int = 0
    seconds: float = 0.0
    document: Dict[str, Any] = field(default_factory=dict, repr=False)

    @classmethod
    def _of(cls, document_json: str, posterior: np.ndarray) -> "Fit":
        document = json.loads(document_json)
        entry = document["superquadrics"][0]
        base = Superquadric.from_entry(entry)
        return cls(
            base.eps1,
            base.eps2,
            base.scale,
            base.rotation,
            base.translation,
            base.inlier_ratio,
            base.residual,
            base.deformation,
            base.a4,
            posterior=posterior,
            observed_extent=np.array(entry.get("observed_extent", [1.0, 1.0, 1.0])),
            unobserved_axes=tuple(entry.get("unobserved_axes", ())),
            method=document["method"],
            points=int(document["points"]),
            seconds=float(document["seconds"]),
            document=document,
        )

    def to_dict(self) -> Dict[str, Any]:
        """The fit document (ARCHITECTURE.md §5), as ``supershape fit --json`` prints it."""
        return json.loads(json.dumps(self.document))


@dataclass(frozen=True)
class Abstraction:
    """Many superquadrics for one object (see :func:`abstract`)."""

    parts: List[Superquadric]
    labels: np.ndarray
    """Per input point (clouds), the index of the part that explains it — ``len(parts) + j``
    for ``subtracted[j]`` — or -1."""
    coverage: float
    """Share of the surface within ``tolerance`` of a part."""
    tolerance: float
    method: str
    seconds: float
    document: Dict[str, Any] = field(repr=False)
    subtracted: List[Superquadric] = field(default_factory=list)
    """Parts subtracted from the union of ``parts``: the hollow of a mug, a bore. The object is
    the union of ``parts`` less the union of these."""

    def to_dict(self) -> Dict[str, Any]:
        """The fit document with one entry per part (``supershape abstract --json``)."""
        return json.loads(json.dumps(self.document))

    def scene(self) -> Dict[str, Any]:
        """The object as a CSG scene (what :func:`scene_mesh` and ``supershape csg`` take): the
        union of the parts less the subtracted ones, min/max blends (the exact solid)."""
        def leaf(part: Superquadric) -> Dict[str, Any]:
            return {"op": "shape", **part.shape}

        root: Dict[str, Any] = {"op": "union", "blend": {"type": "min_max"}, "children": [leaf(p) for p in self.parts]}
        if self.subtracted:
            root = {"op": "difference", "blend": {"type": "min_max"}, "children": [root] + [leaf(p) for p in self.subtracted]}
        return {"root": root}

    def mesh(self, resolution: int = 64) -> MeshArrays:
        """Every part meshed and merged into one array triple; with subtracted parts, the
        carved solid as one closed isosurface of :meth:`scene` (``2.5 × resolution`` cells
        along its longest side), since overlapping meshes cannot show a hollow."""
        if self.subtracted:
            return scene_mesh(self.scene(), int(2.5 * resolution))
        meshes = [part.mesh(resolution) for part in self.parts]
        offsets = np.cumsum([0] + [len(v) for v, _, _ in meshes[:-1]])
        return (
            np.concatenate([v for v, _, _ in meshes]),
            np.concatenate([f + np.uint32(o) for (_, f, _), o in zip(meshes, offsets)]),
            np.concatenate([n for _, _, n in meshes]),
        )


def fit(
    points: Any,
    method: str = "ems",
    outlier_ratio: Optional[float] = None,
    screening: str = "converged",
    deform: Optional[str] = None,
    model: str = "superellipsoid",
) -> Fit:
    """Recover one superquadric from an N×3 point cloud.

    ``method``: ``"ems"`` (probabilistic, robust to noise, outliers and partial views),
    ``"radial"`` or ``"lsq"`` (least squares). ``outlier_ratio``: EMS's outlier prior w in
    [0, 0.99]; ``None`` (default) estimates it from the data. ``screening``: ``"converged"``
    (default) or ``"quick"`` (~2× cheaper, for regions of a larger object). ``deform``:
    ``"taper"``, ``"bend"``, ``"both"`` or ``"auto"`` fits a tapered and/or bent superquadric
    (``auto``: only where the deformation pays by the BIC); the fit's ``deformation`` says which.
    ``model``: ``"supertoroid"`` fits a ring, a torus, a tyre (the fit's ``a4`` is set);
    ``"auto"`` keeps whichever of it and the superellipsoid has the lower BIC
    (``to_dict()["model"]`` says which).

    >>> points, _, _ = synth("clean", points=500, seed=3)
    >>> f = fit(points)
    >>> f.posterior.shape == (500,) and f.to_dict()["method"] == "ems"
    True
    """
    document, posterior = _native.fit(_cloud(points), method, outlier_ratio, screening, deform, model)
    return Fit._of(document, posterior)


def fit_many(
    clouds: Sequence[Any], method: str = "ems", outlier_ratio: Optional[float] = None, screening: str = "converged"
) -> List[Fit]:
    """:func:`fit` of every cloud, in parallel on all cores. A cloud that cannot be fitted
    raises ``ValueError`` naming its index (after all are done)."""
    results = _native.fit_many([_cloud(c, f"cloud {k}") for k, c in enumerate(clouds)], method, outlier_ratio, screening)
    fits = []
    for k, (document, posterior, error) in enumerate(results):
        if error is not None:
            raise ValueError(f"cloud {k}: {error}")
        fits.append(Fit._of(document, posterior))
    return fits


def abstract(
    points: Any,
    faces: Optional[Any] = None,
    method: Optional[str] = None,
    max_primitives: int = 20,
    tolerance: float = 0.01,
    resolution: int = 100,
    deform: bool = False,
) -> Abstraction:
    """Abstract an object as a handful of superquadrics: a point cloud (N×3), or a mesh given
    as ``(vertices, faces)`` or ``points`` with ``faces``. ``method``: ``"hierarchical"``
    (clouds, open meshes) or ``"marching"`` (closed meshes); default by input, and first one
    part — a superellipsoid or a supertoroid — when it explains the input (the result's
    ``method`` is then ``"one-part"``). ``tolerance``
    is a fraction of the bounding-box diagonal. ``deform=True`` lets parts be tapered and bent
    (hierarchical method; each part's ``deformation`` then says how)."""
    if faces is None and isinstance(points, tuple) and len(points) >= 2:
        points, faces = points[0], points[1]
    face_array = None if faces is None else np.ascontiguousarray(faces, dtype=np.uint32)
    document, labels = _native.abstract_shape(_cloud(points), face_array, method, max_primitives, tolerance, resolution, deform)
    doc = json.loads(document)
    return Abstraction(
        parts=[Superquadric.from_entry(e) for e in doc["superquadrics"]],
        labels=labels,
        coverage=float(doc["coverage"]),
        tolerance=float(doc["tolerance"]),
        method=doc["method"],
        seconds=float(doc["seconds"]),
        document=doc,
        subtracted=[Superquadric.from_entry(e) for e in doc.get("subtracted", [])],
    )


def mesh(shape: Shape, resolution: int = 64) -> MeshArrays:
    """A watertight, consistently oriented triangle mesh of a solid (superellipsoid,
    supertoroid, 3D supershape), ``resolution`` segments around its longest ring.

    >>> v, f, n = mesh({"kind": "supertoroid", "eps1": 1, "eps2": 1, "a4": 2}, 32)
    >>> v.shape[1], f.dtype.name
    (3, 'uint32')
    """
    return _native.mesh(_shape_text(shape), resolution)


def outline(shape: Shape, count: int = 512) -> np.ndarray:
    """``count`` points along a curve (superellipse, superformula), evenly spaced by arc
    length: N×2."""
    return _native.outline(_shape_text(shape), count)


def scene_mesh(scene: Union[Mapping[str, Any], str], resolution: int = 100) -> MeshArrays:
    """Mesh an R-function CSG scene (a scene dict ``{"root": node}``, its JSON, or a scene
    code) with the isosurface mesher, ``resolution`` cells along the longest side."""
    text = json.dumps(dict(scene)) if isinstance(scene, Mapping) else scene
    return _native.scene_mesh(text, resolution)


def measure(shape: Shape, rel_tol: float = 1e-10) -> Dict[str, Any]:
    """Every measure of a shape (closed forms where they exist, quadrature to ``rel_tol``
    otherwise): ``area``, ``perimeter``, ``centroid``, ``Ix``, ``Iy``, ``J``, ``pi_n``,
    ``compactness`` for curves; ``volume``, ``surface_area``, ``inertia`` for solids.

    >>> round(measure({"kind": "superellipse", "n": 2})["area"], 12) == round(np.pi, 12)
    True
    """
    return json.loads(_native.measure(_shape_text(shape), rel_tol))


def describe(shape: Shape) -> Dict[str, Any]:
    """The canonical description of a shape (from a description, a :class:`Superquadric` or a
    code): required parameters always, optional ones where they differ from their default."""
    return json.loads(_native.describe(_shape_text(shape)))


def encode(shape: Union[Shape, Mapping[str, Any]], precision: str = "auto") -> str:
    """The shape code of a shape or of a scene dict (``{"root": ...}``): a few bytes as text.
    ``precision``: ``"auto"`` (compact when lossless, else f32), ``"compact"``, ``"precise"``."""
    text = json.dumps(shape.shape) if isinstance(shape, Superquadric) else _shape_text(shape)
    if text.lstrip().startswith("{"):
        return _native.encode(text, precision)
    return _native.encode(_native.describe(text), precision)


def decode(code: str) -> Dict[str, Any]:
    """What a code holds: ``{"shape": description}`` or ``{"scene": {"root": ...}}``."""
    return json.loads(_native.decode(code))


def sample(shape: Shape, count: int, seed: int = 0) -> np.ndarray:
    """``count`` area-uniform random points on a solid's surface (seeded): N×3."""
    return _native.sample(_shape_text(shape), count, seed)


def synth(set: str, index: int = 0, points: int = 1000, seed: int = 0) -> Tuple[np.ndarray, Superquadric, np.ndarray]:
    """Cloud ``index`` of a ``supershape synth`` recipe (``clean``, ``noise``, ``noise5``,
    ``outlier20``, ``outlier50``, ``noise_outlier20``, ``partial60``, ``partial30``, ``demo``):
    (points N×3, the true superquadric, per-point outlier flags)."""
    cloud, truth, is_outlier = _native.synth(set, index, points, seed)
    return cloud, Superquadric.from_entry(json.loads(truth)), is_outlier


def read_points(
    path: str, max_points: Optional[int] = None, sample: Optional[int] = None, vertices: bool = False
) -> np.ndarray:
    """The points of a cloud or mesh file (PLY, PCD, XYZ/CSV/TXT/PTS, OBJ/STL/OFF/GLB), at most
    ``max_points`` (every k-th, streamed). A mesh is a surface: it is read as area-uniform
    samples of it — ``sample`` of them, or twice its vertex count within [20 000, 200 000] —
    and as its vertices only with ``vertices=True``."""
    return _native.read_points(str(path), max_points, sample, vertices)


def write_points(path: str, points: Any, ascii: bool = False) -> None:
    """Write a cloud (format by extension: .ply, .pcd, .xyz, .txt, .csv)."""
    _native.write_points(str(path), _cloud(points), ascii)


def write_mesh(path: str, vertices: Any, faces: Any, ascii: bool = False) -> None:
    """Write a mesh (format by extension: .obj, .stl, .ply, .glb)."""
    _native.write_mesh(str(path), _cloud(vertices, "vertices"), np.ascontiguousarray(faces, dtype=np.uint32), ascii)


def proximity(a: Shape, b: Shape) -> Dict[str, Any]:
    """Signed distance (gap, or minus the penetration depth), closest points, unit normal from
    A to B, and a certificate (the exact distance lies in [distance, distance + certificate])
    of two convex superellipsoids (eps1, eps2 <= 2)."""
    result = json.loads(_native.proximity(_shape_text(a), _shape_text(b)))
    for key in ("point_a", "point_b", "normal"):
        result[key] = np.array(result[key])
    return result


def time_of_impact(a: Shape, velocity_a: Sequence[float], b: Shape, velocity_b: Sequence[float], max_time: float) -> Optional[float]:
    """The first time in [0, max_time] at which A and B, translating with these velocities,
    touch; ``None`` if they do not, 0 if they already overlap."""
    va = [float(v) for v in velocity_a]
    vb = [float(v) for v in velocity_b]
    return _native.time_of_impact(_shape_text(a), va, _shape_text(b), vb, float(max_time))


def optimize(
    shape: Shape,
    vary: Union[Mapping[str, Tuple[float, float]], Sequence[str]],
    minimize: Optional[str] = None,
    maximize: Optional[str] = None,
    subject_to: Sequence[str] = (),
    starts: int = 4,
    seed: int = 0,
) -> Dict[str, Any]:
    """Optimise a shape's parameters: ``vary`` maps parameter names to (lo, hi) (or is a list
    of ``"n=0.5..20"``), one of ``minimize`` / ``maximize`` names a measure, ``subject_to``
    holds constraints such as ``"area>=2"``. Returns the optimum: ``values``, ``objective``,
    ``constraints``, ``shape`` (the optimal description).

    >>> best = optimize({"kind": "superellipse", "n": 3}, {"n": (1.0, 10.0)}, maximize="compactness")
    >>> 4.3 < best["shape"]["n"] < 4.5
    True
    """
    if (minimize is None) == (maximize is None):
        raise ValueError("give exactly one of minimize= and maximize=")
    if isinstance(vary, Mapping):
        vary = [f"{name}={lo}..{hi}" for name, (lo, hi) in vary.items()]
    objective = minimize if minimize is not None else maximize
    return json.loads(
        _native.optimize(_shape_text(shape), list(vary), objective, maximize is not None, list(subject_to), starts, seed)
    )
