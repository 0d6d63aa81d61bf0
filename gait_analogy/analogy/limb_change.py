"""Each limb's change made by B's own motion of that limb, where the pose alignment put
A's limbs off B's.

Takes a :class:`fit.Fit` on B's frames, B (pose space), A and A' at B's frames, B's stride
phase, the limbs' joint names and optionally the paws' stance weights; gives the fit with
every limb's change played on B's own curves (in stance and in swing for the hind limbs).
"""

import functools

import numpy as np

from ..frame_curves import gaussian_smooth
from ..motion import Motion
from .fit import SPREAD_FLOOR, Fit
from .stride_harmonics import HARMONICS, repeating, stride_waves


def limbs_at_their_phase(spatial: Fit, motion: Motion, healthy: np.ndarray,
                         affected: np.ndarray, phase: np.ndarray, limbs, /, *,
                         stances: tuple | None = None) -> Fit:
    """``spatial`` with the change of every limb made by B's own motion of that limb
    (:func:`change_by_own_motion`) where the pose alignment put the limbs off B's in their
    swing.

    b(t) is on B's frames through the pose alignment of A onto B, which matches whole poses:
    two unlike walks keep other lags between their limbs (on the shared real dog a slow,
    straight walk with each paw down three quarters of the stride, against a faster, turning
    one: the alignment put A's limbs 0.1 to 0.2 of a stride off B's in their swing), and a
    change of a limb's swing came at another moment of B's. ``healthy`` and ``affected``
    (frames_B, dofs) are A and A' at B's frames (the pose alignment), ``phase`` (frames_B,)
    B's stride phase, ``limbs`` the joint names of each limb. The limbs' rotations in A and
    in B, each DOF over its spread, are taken as a linear trend and the first four harmonics
    of B's phase (least squares); their lag is the share of a stride, within half a stride,
    by which B's cycle of every limb's DOFs together best matches A's (least squares over a
    stride, to 1/200 of a stride): one figure over all the limbs, which a limb's own noise
    moves less than its own lag. Where it exceeds :data:`LIMB_LAG`, the alignment does not
    match the two walks' limbs, and every limb's DOFs get a = 1 and b(t) the change as A's
    own motion of each DOF makes it, played on B's. With less than a whole stride of B, or
    the lag within :data:`LIMB_LAG`, ``spatial`` is returned as it is.
    ``stances``: optionally A's and B's stance weights on B's frames, (frames_B, 4) each
    (:func:`stance_weights`; paws LH, LF, RH, RF, the order of ``limbs``): the hind limbs'
    change is then made separately in stance and in swing (:func:`change_by_stance_and_swing`).
    Not the fore limbs': on the shared real dog their change followed the pelvis hiked with
    the lame hind's stance (held by the planted fore paw), which comes at another moment of
    another walk's fore stance, and B' of an uncut session lost a twentieth of the condition
    recovered.
    """
    phase = np.asarray(phase, dtype=np.float64)
    if phase[-1] - phase[0] < 1:
        return spatial
    columns = [[motion.index(f"{joint}.rot_{axis}") for joint in limb for axis in "xyz"
                if f"{joint}.rot_{axis}" in motion.dof_names] for limb in limbs]
    source, target = np.asarray(healthy), motion.values
    every = [column for limb in columns for column in limb]
    if not every or abs(_cycle_lag(source[:, every], target[:, every], phase)) <= LIMB_LAG:
        return spatial
    a, b = spatial.a.copy(), spatial.b.copy()
    for paw, limb in enumerate(columns):
        if not limb:
            continue
        a[:, limb] = 1.0
        if stances is not None and paw in _HIND:
            b[:, limb] = change_by_stance_and_swing(
                source[:, limb], np.asarray(affected)[:, limb], target[:, limb],
                stances[0][:, paw], stances[1][:, paw])
        else:
            b[:, limb] = change_by_own_motion(source[:, limb], np.asarray(affected)[:, limb],
                                              target[:, limb])
    return Fit(a=a, b=b, source_mean=spatial.source_mean)


_HIND = (0, 2)  # the hind paws' places in LH, LF, RH, RF


def change_by_own_motion(healthy: np.ndarray, affected: np.ndarray, target: np.ndarray,
                         /) -> np.ndarray:
    """The change (frames_B, k) that B's own motion ``target`` (frames_B, k) gets where each
    DOF changes with its own motion as in A: ``affected - healthy`` (A' and A at the same
    frames, (frames, k)) fitted per DOF by least squares as a constant, a scale of A's curve
    about its mean and a scale of its rate of change per frame (a lead), and those three
    played on B's curve.

    A change that follows the dog's own limb angles (a hip's range cut about its neutral, a
    swing shortened or played ahead) is then sized and timed by B's own swing, stride by
    stride, where b(t) as it is carries A's swing, larger at a faster walk, and A's strides'
    differences. The rate of change is per frame of B's, to which A's curves are aligned, so
    a lead of a share of A's stride becomes the same share of B's.
    """
    change = np.empty(np.shape(target))
    for k in range(change.shape[1]):
        coefficients = np.linalg.lstsq(_own_motion(healthy[:, k]),
                                       affected[:, k] - healthy[:, k], rcond=None)[0]
        change[:, k] = _own_motion(target[:, k]) @ coefficients
    return change


def change_by_stance_and_swing(healthy: np.ndarray, affected: np.ndarray,
                               target: np.ndarray, healthy_stance: np.ndarray,
                               target_stance: np.ndarray, /) -> np.ndarray:
    """The change (frames_B, k) of B's motion ``target`` (frames_B, k) where each DOF changes
    with its own motion as in A, and differently in the limb's stance and in its swing: as
    :func:`change_by_own_motion` (A' and A as ``affected`` and ``healthy``, (frames, k)), but
    the constant and the scale of A's curve fitted for A's stance and for A's swing
    (``healthy_stance`` (frames,), 1 in stance, 0 in swing, blended between) and played on B's
    stance and swing (``target_stance`` (frames_B,)); one lead for both.

    A paw kept planted, a hip's range cut through the stance or a swing shortened changes a
    limb by so many degrees through its stance and otherwise in its swing; B, walking with
    each paw down longer than A, gets the stance's change through its own longer stance. A
    DOF keeps the change of :func:`change_by_own_motion` unless the split leaves at most
    :data:`SPLIT_GAIN` of the squared residual that a single fit leaves on A: A's frames
    follow one another closely, and a split that explains little of them follows their noise.
    """
    change = np.empty(np.shape(target))
    for k in range(change.shape[1]):
        delta = affected[:, k] - healthy[:, k]
        fits = []
        for columns, played in ((_own_motion(healthy[:, k]), _own_motion(target[:, k])),
                                (_split(_own_motion(healthy[:, k]), healthy_stance),
                                 _split(_own_motion(target[:, k]), target_stance))):
            coefficients = np.linalg.lstsq(columns, delta, rcond=None)[0]
            fits.append((np.sum((columns @ coefficients - delta) ** 2), played @ coefficients))
        (single_residual, single), (residual, split) = fits
        change[:, k] = split if residual <= SPLIT_GAIN * single_residual else single
    return change


SPLIT_GAIN = 0.3  # share of the single fit's squared residual a stance/swing split must reach


def _split(own, stance):
    """Own-motion columns (frames, 3) (:func:`_own_motion`) as (frames, 5): the constant and
    the curve once weighted by ``stance`` (frames,) and once by the swing, one rate."""
    stance = stance[:, None]
    return np.hstack([own[:, :2] * stance, own[:, :2] * (1 - stance), own[:, 2:]])


def stance_weights(contact: np.ndarray, fps: float, times: np.ndarray | None = None
                   ) -> np.ndarray:
    """Stance weights (frames, 4), 1 in stance and 0 in swing, from paw contacts (frames, 4)
    (booleans or 0/1) blended over :data:`STANCE_BLEND` seconds at touchdown and lift-off, at
    fractional frames ``times`` (k,) (then (k, 4)) or at every frame."""
    contact = np.asarray(contact, dtype=np.float64)
    blended = np.clip(gaussian_smooth(contact, STANCE_BLEND * fps), 0.0, 1.0)
    if times is None:
        return blended
    frames = np.arange(contact.shape[0], dtype=np.float64)
    return np.column_stack([np.interp(times, frames, column) for column in blended.T])


STANCE_BLEND = 0.05  # s: a paw's stance blended in and out over this


def _own_motion(curve):
    """(frames, 3) columns of one DOF's curve (frames,): a constant, the curve about its mean
    and its rate of change per frame."""
    return np.column_stack([np.ones_like(curve), curve - curve.mean(), np.gradient(curve)])


# strides: the limbs' lag together beyond which the pose alignment did not match the two
# walks' limbs: 0.13 on the uncut real sessions (each limb 0.095 to 0.155), at most 0.01 on
# every other case (cut at strides, made-up, marker captures; each limb up to 0.04).
LIMB_LAG = 0.07
_LAGS = np.linspace(-0.5, 0.5, 201)  # strides: the lags :func:`_cycle_lag` tries
_CYCLE = np.linspace(0.0, 1.0, 200, endpoint=False)  # phases of a stride it compares


def _cycle_lag(source, target, phase):
    """The share of a stride (-0.5 to 0.5) by which the cycle of ``target`` (frames, k),
    each curve over its spread, best matches that of ``source`` (the same shape): ``source``
    at stride phase p looks like ``target`` at p + lag (``phase`` (frames,) of both)."""
    def cycle(values):
        spread = values.std(axis=0)
        spread = np.where(spread > SPREAD_FLOOR, spread, 1.0)
        return repeating(values / spread, phase)

    # the squared distance of the cycles over the phases compared, |W_lag t - W s|^2 with W
    # the harmonics at those phases, t and s the amplitudes, less |W s|^2 (the same for every
    # lag): products of the harmonics' 2 h x 2 h sums (:func:`_lagged_wave_products`), not
    # the cycles themselves (lags x phases x curves)
    target_amplitudes, source_amplitudes = cycle(target), cycle(source)
    squares, products = _lagged_wave_products()
    cost = (np.einsum("lab,ab->l", squares, target_amplitudes @ target_amplitudes.T)
            - 2 * np.einsum("lab,ab->l", products, target_amplitudes @ source_amplitudes.T))
    return float(_LAGS[int(np.argmin(cost))])


@functools.cache
def _lagged_wave_products():
    """For every lag :func:`_cycle_lag` tries, the stride's harmonics over a cycle at that
    lag (W_lag, (cycle phases, 2 * harmonics)) times themselves and times the harmonics at no
    lag: (W_lag^T W_lag, W_lag^T W_0), each (lags, 2 * harmonics, 2 * harmonics), made once."""
    phases = (_CYCLE[None, :] + _LAGS[:, None]).ravel()
    lagged = stride_waves(phases, HARMONICS).reshape(_LAGS.size, _CYCLE.size, -1)
    unlagged = stride_waves(_CYCLE, HARMONICS)
    return (np.einsum("lpa,lpb->lab", lagged, lagged),
            np.einsum("lpa,pb->lab", lagged, unlagged))
