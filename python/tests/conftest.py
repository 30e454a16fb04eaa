import numpy as np
import pytest

import supershape


@pytest.fixture(scope="session")
def noisy_cloud():
    """A 1000-point cloud of the `noise` recipe and its truth."""
    points, truth, _ = supershape.synth("noise", index=3, points=1000, seed=11)
    return points, truth


def volumetric_agreement(a, b, samples=20000, seed=0):
    """IoU of two superquadrics by Monte Carlo in the union of their bounding spheres."""
    rng = np.random.default_rng(seed)
    radius = max(np.max(a.scale), np.max(b.scale)) * 1.01
    centre = (a.translation + b.translation) / 2
    reach = radius + np.linalg.norm(a.translation - b.translation) / 2
    points = centre + rng.uniform(-reach, reach, size=(samples, 3))
    ina, inb = a.inside_outside(points) < 1, b.inside_outside(points) < 1
    return np.sum(ina & inb) / max(1, np.sum(ina | inb))
