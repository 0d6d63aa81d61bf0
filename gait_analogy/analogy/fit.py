"""The fit of A' on A per DOF (thesis eq. 3 to 6, in the consistent direction A -> A').

For one DOF with time-aligned curves x = A~ and y = A'~ (frames,), find smooth a(t), b(t) with
``y ~ a x + b`` by minimizing::

    E(a, b) = ||diag(x) a + b - y||^2 + wa r^2 ||D a||^2 + wb r^2 ||D b||^2 + eps ||a - 1||^2

Conventions that make the result meaningful whatever the units:

- **About each subject's own posture.** x and y are taken relative to A's mean, and B' is made
  about B's mean: ``B' = mean(B) + a (B - mean(B)) + b``. Offsetting a DOF by a constant in A,
  A' and B then offsets B' by the same constant, which the thesis's plain form does not do
  when a != 1.
- **Unit-free weights.** x and y are divided by the spread s of A and A' about A's mean (their
  RMS), so a DOF that moves 1 degree or 60, in degrees or radians, gets the same fit; b comes
  back multiplied by s. The weights are those of curves of unit spread sampled at 60 fps: at
  another rate the difference terms are rescaled by ``r = fps / 60`` so that a(t) and b(t) keep
  the same smoothness in seconds. The thesis's values wa = 2e6, wb = 2 are the defaults.
- **First differences.** D is the (frames - 1, frames) forward-difference matrix. The thesis's
  eq. 5 uses central differences inside, whose null space holds the frame-to-frame alternating
  sequence, so noise at the highest frequency would pass its smoothing untouched.
- **A DOF that does not move.** Where x carries no information (A's spread under 1e-6 of the
  pair's), a = 1 and b is the smoothed offset; elsewhere a small ``eps`` pull of a towards 1
  keeps the system well-posed. Never NaN.
- **A scale only where the change is one** (``min_scale_share``, the spatial fit's 0.9). With
  b(t) nearly free, a(t) is set by the curves' details: a change that comes and goes with the
  stride (a paw lifted higher at mid-swing, a stiffer swing) is taken in part for a scale of
  the whole swing, and that scale, applied to B's own swing, changes B at every phase. Where a
  constant scale of A's curve (least squares) explains less than that share of the variance
  of A''s change y - x, the DOF gets a = 1 and the change is carried as it is at each moment,
  b(t) = y - x smoothed; where it explains more (a hip's range cut by a third), a(t) is fitted.

The normal equations form a symmetric positive definite system with bandwidth 2 when a and b
are interleaved, solved by banded Cholesky in O(frames) per DOF.
"""

from dataclasses import dataclass

import numpy as np

from ..errors import GaitAnalogyError
from ..frame_curves import solve_tridiagonal

REFERENCE_FPS = 60.0
_PRIOR_A = 1e-6
SPREAD_FLOOR = 1e-9
_STILL = 1e-6  # A's spread, relative to A and A' together, below which a DOF does not move


@dataclass(frozen=True)
class Weights:
    """Smoothness weights of a(t) and b(t), unit-free (see the module docstring)."""

    wa: float = 2e6
    wb: float = 2.0

    def __post_init__(self):
        if not (self.wa >= 0 and self.wb >= 0):
            raise GaitAnalogyError(f"weights must be non-negative; got wa={self.wa}, wb={self.wb}")


DEFAULT_WEIGHTS = Weights()  # the thesis's wa, wb


@dataclass(frozen=True)
class Fit:
    """Per-DOF analogy parameters on the target's frames.

    ``a`` is unitless, ``b`` in the DOF's units; both (frames, dofs). ``source_mean`` (dofs,)
    is A's posture about which the fit was made.
    """

    a: np.ndarray
    b: np.ndarray
    source_mean: np.ndarray

    def apply(self, target: np.ndarray) -> np.ndarray:
        """Thesis eq. 7 about the target's own posture: (frames, dofs) -> (frames, dofs)."""
        target_mean = target.mean(axis=0)
        return target_mean + self.a * (target - target_mean) + self.b


def fit(healthy: np.ndarray, affected: np.ndarray, /, *, weights: Weights = Weights(),
        fps: float = REFERENCE_FPS, min_scale_share: float = 0.0) -> Fit:
    """Fit ``affected ~ a * healthy + b`` per DOF on time-aligned curves of shape (frames, dofs).

    ``min_scale_share`` (0 to 1): DOFs whose change from ``healthy`` to ``affected`` a constant
    scale of ``healthy`` explains less of (share of its variance) get a = 1 (see the module
    docstring); 0 fits a(t) everywhere.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0, 4 * np.pi, 240)[:, None]
    >>> f = fit(10 * np.sin(t), 5 * np.sin(t) + 3)
    >>> round(float(f.a.mean()), 3), round(float(f.b.mean()), 3)
    (0.5, 3.0)
    """
    x = np.asarray(healthy, dtype=np.float64)
    y = np.asarray(affected, dtype=np.float64)
    if x.shape != y.shape or x.ndim != 2:
        raise GaitAnalogyError(
            f"fit needs two aligned (frames, dofs) arrays; got {x.shape} and {y.shape}"
        )
    if x.shape[0] < 2:
        raise GaitAnalogyError("fit needs at least 2 aligned frames")
    if not (np.isfinite(x).all() and np.isfinite(y).all()):
        raise GaitAnalogyError("aligned curves contain NaN or infinite values; fill gaps first")
    mean = x.mean(axis=0)
    xc, yc = x - mean, y - mean
    spread = np.sqrt(0.5 * (np.mean(xc**2, axis=0) + np.mean(yc**2, axis=0)))
    spread = np.where(spread > SPREAD_FLOOR, spread, 1.0)
    xn, yn = xc / spread, yc / spread
    rate = (fps / REFERENCE_FPS) ** 2
    still = np.sqrt(np.mean(xn**2, axis=0)) < _STILL
    if min_scale_share > 0:
        still |= scale_share(xn, yn) < min_scale_share
    # the change smoothed for every DOF (the still ones keep it), a(t) and b(t) fitted for
    # the others
    a, b = np.ones_like(xn), smooth(yn - xn, weights.wb * rate)
    a[:, ~still], b[:, ~still] = _solve(xn[:, ~still], yn[:, ~still], weights.wa * rate,
                                        weights.wb * rate)
    return Fit(a=a, b=b * spread, source_mean=mean)


def scale_share(healthy: np.ndarray, affected: np.ndarray, /) -> np.ndarray:
    """Per DOF (dofs,), the share of the variance of the change ``affected - healthy`` that a
    constant scale of ``healthy`` explains (least squares), both (frames, dofs) about
    ``healthy``'s mean: 1 for a pure change of range, near 0 for a change that comes and goes
    at some phases."""
    x = np.asarray(healthy, dtype=np.float64)
    change = np.asarray(affected, dtype=np.float64) - x
    change = change - change.mean(axis=0)
    x = x - x.mean(axis=0)
    power = np.sum(x**2, axis=0)
    covariance = np.sum(change * x, axis=0)
    explained = covariance**2 / np.maximum(power, np.finfo(float).tiny)
    return explained / np.maximum(np.sum(change**2, axis=0), np.finfo(float).tiny)


def smooth(y, w):
    """argmin_b ||b - y||^2 + w ||D b||^2 for each column of y (frames, k)."""
    n = y.shape[0]
    if not y.shape[1]:
        return y.copy()
    diagonal = 1.0 + w * np.r_[1.0, np.full(n - 2, 2.0), 1.0]
    return solve_tridiagonal(np.full(n - 1, -w), diagonal, np.full(n - 1, -w), y)


def _solve(x, y, wa, wb):
    """The normal equations of every DOF solved at once; x, y (frames, dofs) -> a, b.

    Per frame i the unknowns (a_i, b_i) of each DOF are a block of two, coupled to the next
    frame's by the smoothness weights: a block-tridiagonal system per DOF.
    """
    n, dofs = x.shape
    second = np.ones(n)
    second[1:-1] = 2.0  # diagonal of D^T D
    diagonal = np.empty((n, dofs, 2, 2))
    diagonal[..., 0, 0] = x**2 + (wa * second + _PRIOR_A)[:, None]
    diagonal[..., 0, 1] = diagonal[..., 1, 0] = x
    diagonal[..., 1, 1] = (1.0 + wb * second)[:, None]
    beside = np.zeros((n - 1, dofs, 2, 2))  # a_i -- a_{i+1} and b_i -- b_{i+1}
    beside[..., 0, 0], beside[..., 1, 1] = -wa, -wb
    rhs = np.stack([x * y + _PRIOR_A, y], axis=-1)[..., None]
    solution = solve_tridiagonal(beside, diagonal, beside, rhs)[..., 0]
    return solution[..., 0], solution[..., 1]
