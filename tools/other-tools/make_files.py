"""Writes the files of tests/data/other-tools with other tools than supershape's own writers:
trimesh's primitives exported by trimesh (STL, OBJ, PLY, OFF, GLB, a two-node GLB scene) and a
figure saved by matplotlib's SVG backend. Run by hand (not in CI):

    python -m venv /tmp/venv && /tmp/venv/bin/pip install trimesh==5.2.5 matplotlib==3.11.2 scipy
    apt-get install inkscape   # 1.2.2 on Debian 12
    /tmp/venv/bin/python tools/other-tools/make_files.py tests/data/other-tools

`inkscape_source.svg` is written by hand (an ellipse turned by its own transform and a rounded
rectangle in a translated layer); Inkscape's rewrite of it is what the tests read.
"""
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("svg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import trimesh  # noqa: E402

out = Path(sys.argv[1])
out.mkdir(parents=True, exist_ok=True)
meshes = {
    # name: (mesh, formats)
    "box": (trimesh.creation.box(extents=[2, 3, 4]), ["stl", "obj", "ply", "off", "glb"]),
    "cylinder": (trimesh.creation.cylinder(radius=1, height=4, sections=32), ["stl", "obj", "ply", "off", "glb"]),
    "capsule": (trimesh.creation.capsule(height=2, radius=1, count=[16, 16]), ["ply", "glb"]),
    "icosphere": (trimesh.creation.icosphere(subdivisions=3, radius=1.5), ["off", "stl"]),
    "torus": (trimesh.creation.torus(major_radius=2, minor_radius=0.5, major_sections=32, minor_sections=16), ["obj", "glb"]),
}
for name, (mesh, formats) in meshes.items():
    for ext in formats:
        mesh.export(out / f"{name}.{ext}")
# Two boxes placed by their nodes' transforms (a translation and a quarter turn about z).
scene = trimesh.Scene()
scene.add_geometry(trimesh.creation.box(extents=[1, 1, 1]), node_name="a", transform=trimesh.transformations.translation_matrix([5, 0, 0]))
turn = trimesh.transformations.rotation_matrix(np.pi / 2, [0, 0, 1])
turn[:3, 3] = [0, 0, 3]
scene.add_geometry(trimesh.creation.box(extents=[2, 1, 1]), node_name="b", transform=turn)
scene.export(out / "two_boxes_scene.glb")

# A filled ellipse patch in a matplotlib figure (figure and axes backgrounds, ticks, glyphs).
fig, ax = plt.subplots(figsize=(4, 3))
ax.add_patch(matplotlib.patches.Ellipse((0.5, 0.5), 0.6, 0.3, angle=30, color="k"))
ax.set_xlim(0, 1)
ax.set_ylim(0, 1)
fig.savefig(out / "matplotlib_ellipse.svg")

# Inkscape (Debian's 1.2.2) turning every shape of a drawing into paths, as it saves them:
# arcs with repeated parameters, rounded corners as Béziers, its namedview and namespaces.
subprocess.run(
    ["inkscape", str(out / "inkscape_source.svg"), "--actions=select-all:all;object-to-path", "--export-type=svg",
     f"--export-filename={out / 'inkscape_object_to_path.svg'}"],
    check=True,
)
