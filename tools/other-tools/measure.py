"""The README's table of files other tools wrote: for each mesh of tests/data/other-tools,
`fit F --model auto` (its IoU with the analytic shape trimesh's mesh approximates, by 10^6
Monte Carlo points in [-3, 3]^3), `abstract F` and `eval-abstraction F parts.json`. Prints
Markdown rows. Needs numpy; run by hand:

    python3 tools/other-tools/measure.py target/release/supershape box.stl cylinder.stl ...
    D=/some/folder/ python3 tools/other-tools/measure.py target/release/supershape torus.stl
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

binary = sys.argv[1]
folder = os.environ.get("D", os.path.join(os.path.dirname(__file__), "../../tests/data/other-tools/"))


def run(*args):
    out = subprocess.run([binary, *args], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def inside(p, s):
    """F < 1 of a fit-document entry (a supertoroid where it has a4)."""
    q = (p - np.array(s["translation"])) @ np.array(s["rotation"])
    x, y, z = (np.abs(q[:, i] / s["scale"][i]) for i in range(3))
    e1, e2 = s["eps1"], s["eps2"]
    with np.errstate(all="ignore"):
        xy = x ** (2 / e2) + y ** (2 / e2)
        f = np.abs(xy ** (e2 / 2) - s["a4"]) ** (2 / e1) + z ** (2 / e1) if s.get("a4") else xy ** (e2 / e1) + z ** (2 / e1)
    return f < 1


truth = {
    "box": lambda p: (np.abs(p[:, 0]) < 1) & (np.abs(p[:, 1]) < 1.5) & (np.abs(p[:, 2]) < 2),
    "cylinder": lambda p: (p[:, 0] ** 2 + p[:, 1] ** 2 < 1) & (np.abs(p[:, 2]) < 2),
    "capsule": lambda p: np.hypot(np.hypot(p[:, 0], p[:, 1]), np.maximum(np.abs(p[:, 2]) - 1, 0)) < 1,
    "icosphere": lambda p: (p**2).sum(1) < 1.5**2,
    "torus": lambda p: (np.hypot(p[:, 0], p[:, 1]) - 2) ** 2 + p[:, 2] ** 2 < 0.25,
}
points = np.random.default_rng(0).uniform(-3, 3, (1_000_000, 3))
for name in sys.argv[2:]:
    path = os.path.join(folder, name)
    fit = run("fit", path, "--model", "auto", "--json")
    a, b = inside(points, fit["superquadrics"][0]), truth[name.split(".")[0]](points)
    parts = run("abstract", path, "--json")
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(parts, f)
    m = run("eval-abstraction", path, f.name, "--json")
    os.unlink(f.name)
    print(
        f"| `{name}` | {fit['model']['chosen']} | {(a & b).sum() / (a | b).sum():.4f} | {len(parts['superquadrics'])} "
        f"| {100 * m['chamfer_l1_over_diagonal']:.2f} % | {m['iou']:.3f} |"
    )
