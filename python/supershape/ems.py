"""A drop-in for the EMS package's ``EMS_recovery`` (Liu et al., CVPR 2022).

An EMS script switches by changing one import::

    # from EMS.EMS_recovery import EMS_recovery
    from supershape.ems import EMS_recovery

    sq, p = EMS_recovery(point, OutlierRatio=0.2)
    sq.shape, sq.scale, sq.euler, sq.translation, sq.RotM

Conventions are EMS's: ``shape`` = [eps1, eps2] (eps1 north–south, along the superquadric's z
axis), ``scale`` = [a1, a2, a3], ``euler`` = intrinsic ZYX angles [z, y, x] in radians with
``RotM`` = Rz @ Ry @ Rx, ``translation`` the centre; a world point is RotM @ p + translation.
``p`` is each point's posterior probability of being an inlier.

Arguments honoured: ``point`` (N×3) and ``OutlierRatio`` (the fixed outlier prior w; 0 turns
the outlier model off, so every posterior is 1 as in EMS; pass ``None`` to have it estimated
from the data, which EMS cannot do and which is what holds up at 50 % outliers).

Accepted with no equivalent (supershape's EM has its own convergence tests, starts and
similarity switches, and always works on a normalised copy of the cloud, so results do not
depend on them): ``MaxIterationEM``, ``ToleranceEM``, ``RelativeToleranceEM``,
``MaxOptiIterations``, ``Sigma``, ``MaxiSwitch``, ``AdaptiveUpperBound`` (the fit bounds the
unseen extent itself and reports it: :attr:`superquadric.unobserved_axes`), ``Rescale``.
"""

from __future__ import annotations

from typing import Any, Optional, Tuple

import numpy as np

from . import Fit, fit

__all__ = ["EMS_recovery", "superquadric", "rotations"]


def _euler_to_rotm(euler: Any) -> np.ndarray:
    z, y, x = np.asarray(euler, dtype=np.float64)
    rz = np.array([[np.cos(z), -np.sin(z), 0.0], [np.sin(z), np.cos(z), 0.0], [0.0, 0.0, 1.0]])
    ry = np.array([[np.cos(y), 0.0, np.sin(y)], [0.0, 1.0, 0.0], [-np.sin(y), 0.0, np.cos(y)]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, np.cos(x), -np.sin(x)], [0.0, np.sin(x), np.cos(x)]])
    return rz @ ry @ rx


class rotations:
    """EMS's rotation holder: ``euler`` (ZYX, radians) and ``RotM`` kept in step."""

    def __init__(self, euler: Any = (0.0, 0.0, 0.0)) -> None:
        self.euler = euler

    @property
    def euler(self) -> np.ndarray:
        return self._euler

    @euler.setter
    def euler(self, value: Any) -> None:
        self._euler = np.asarray(value, dtype=np.float64).copy()

    @property
    def RotM(self) -> np.ndarray:
        """Rz(z) @ Ry(y) @ Rx(x)."""
        return _euler_to_rotm(self._euler)


class superquadric:
    """EMS's result object: ``shape``, ``scale``, ``euler``, ``translation``, ``RotM``; also
    ``fit`` (the :class:`supershape.Fit` with everything else the fit measured)."""

    def __init__(self, shape: Any, scale: Any, euler: Any, translation: Any, fit: Optional[Fit] = None) -> None:
        self.shape = np.asarray(shape, dtype=np.float64)
        self.scale = np.asarray(scale, dtype=np.float64)
        self.euler = np.asarray(euler, dtype=np.float64)
        self.translation = np.asarray(translation, dtype=np.float64)
        self.fit = fit

    @property
    def RotM(self) -> np.ndarray:
        return _euler_to_rotm(self.euler)

    @property
    def unobserved_axes(self) -> Tuple[int, ...]:
        """Semi-axes whose extent the points did not span (empty when unknown)."""
        return self.fit.unobserved_axes if self.fit is not None else ()

    def __repr__(self) -> str:
        return f"superquadric(shape={self.shape}, scale={self.scale}, euler={self.euler}, translation={self.translation})"


def EMS_recovery(
    point: Any,
    OutlierRatio: Optional[float] = 0.1,
    MaxIterationEM: int = 20,
    ToleranceEM: float = 1e-3,
    RelativeToleranceEM: float = 1e-1,
    MaxOptiIterations: int = 3,
    Sigma: float = 0,
    MaxiSwitch: int = 2,
    AdaptiveUpperBound: bool = False,
    Rescale: bool = True,
) -> Tuple[superquadric, np.ndarray]:
    """EMS's signature and defaults; returns ``(sq, p)`` as EMS does (see the module doc for
    which arguments are honoured)."""
    f = fit(point, method="ems", outlier_ratio=OutlierRatio)
    sq = superquadric([f.eps1, f.eps2], f.scale, f.euler_zyx, f.translation, fit=f)
    return sq, f.posterior
