"""The EMS drop-in: EMS's signature, return values and conventions."""

import inspect

import numpy as np

import supershape
from supershape.ems import EMS_recovery, superquadric
from conftest import volumetric_agreement


def ems_radial_distance(point, x):
    """EMS's own distance (its `Distance`): radial distance to the surface in the canonical frame."""
    from supershape.ems import rotations

    r = rotations(x[5:8]).RotM
    local = point @ r - x[8:11] @ r
    norm = np.linalg.norm(local, axis=1)
    f = ((local[:, 0] / x[2]) ** 2) ** (1 / x[1]) + ((local[:, 1] / x[3]) ** 2) ** (1 / x[1])
    f = f ** (x[1] / x[0]) + ((local[:, 2] / x[4]) ** 2) ** (1 / x[0])
    return norm * np.abs(f ** (-x[0] / 2) - 1)


def test_signature_and_defaults_are_ems():
    parameters = inspect.signature(EMS_recovery).parameters
    assert list(parameters) == [
        "point", "OutlierRatio", "MaxIterationEM", "ToleranceEM", "RelativeToleranceEM",
        "MaxOptiIterations", "Sigma", "MaxiSwitch", "AdaptiveUpperBound", "Rescale",
    ]
    defaults = {k: p.default for k, p in parameters.items() if k != "point"}
    assert defaults == {
        "OutlierRatio": 0.1, "MaxIterationEM": 20, "ToleranceEM": 1e-3, "RelativeToleranceEM": 1e-1,
        "MaxOptiIterations": 3, "Sigma": 0, "MaxiSwitch": 2, "AdaptiveUpperBound": False, "Rescale": True,
    }


def test_results_follow_ems_conventions():
    points, truth, is_outlier = supershape.synth("outlier20", index=2, points=1000, seed=8)
    sq, p = EMS_recovery(points, OutlierRatio=0.2, MaxIterationEM=30, Rescale=False)
    assert isinstance(sq, superquadric) and p.shape == (len(points),)
    assert sq.shape.shape == (2,) and sq.scale.shape == (3,) and sq.euler.shape == (3,) and sq.translation.shape == (3,)
    # RotM = Rz(z) Ry(y) Rx(x) of the ZYX Euler angles, and the same rotation the fit found.
    z, y, x = sq.euler
    rz = np.array([[np.cos(z), -np.sin(z), 0], [np.sin(z), np.cos(z), 0], [0, 0, 1]])
    ry = np.array([[np.cos(y), 0, np.sin(y)], [0, 1, 0], [-np.sin(y), 0, np.cos(y)]])
    rx = np.array([[1, 0, 0], [0, np.cos(x), -np.sin(x)], [0, np.sin(x), np.cos(x)]])
    assert np.allclose(sq.RotM, rz @ ry @ rx) and np.allclose(sq.RotM, sq.fit.rotation, atol=1e-8)
    # EMS's parameter vector order, read by EMS's own distance: inliers lie on the surface.
    x = np.concatenate([sq.shape, sq.scale, sq.euler, sq.translation])
    assert np.allclose(x, sq.fit.x)
    inliers = ~is_outlier
    assert np.median(ems_radial_distance(points[inliers], x)) < 0.01 * np.mean(sq.scale)
    # The posterior separates the outliers.
    assert np.mean(p[inliers] > 0.5) > 0.95 and np.mean(p[is_outlier] < 0.5) > 0.9
    found = supershape.Superquadric(sq.shape[0], sq.shape[1], sq.scale, sq.RotM, sq.translation)
    assert volumetric_agreement(found, truth) > 0.9


def test_outlier_ratio_zero_turns_the_outlier_model_off():
    points, _, _ = supershape.synth("clean", index=0, points=500, seed=2)
    _, p = EMS_recovery(points, OutlierRatio=0)
    assert np.all(p == 1)
