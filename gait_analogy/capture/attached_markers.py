"""Markers carried from one animated skeleton onto another by forward kinematics.

A marker sits on the skin of one segment: in that segment's moving frame it stays (nearly)
still. :func:`attach` finds that place from a capture and the skeleton rebuilt from it;
:func:`place` puts the markers on another motion of the same skeleton (B' from B).
"""

import numpy as np

from ..errors import GaitAnalogyError


def attach(markers: np.ndarray, bones: np.ndarray, segment: np.ndarray) -> np.ndarray:
    """Each marker's position in its segment's frame: (markers, 3), metres.

    ``markers`` (frames, markers, 3) world positions with NaN gaps; ``bones`` (frames, bones,
    4, 4) world matrices of the segments; ``segment`` (markers,) index of each marker's bone.
    The median over the frames where the marker is seen, so soft-tissue wobble and noise do
    not move it.
    """
    markers = np.asarray(markers, dtype=np.float64)
    if markers.shape[0] != bones.shape[0]:
        raise GaitAnalogyError(
            f"markers have {markers.shape[0]} frames but the skeleton {bones.shape[0]}"
        )
    frames = bones[:, segment]  # (frames, markers, 4, 4)
    rotation, origin = frames[..., :3, :3], frames[..., :3, 3]
    local = np.einsum("fmji,fmj->fmi", rotation, markers - origin)  # R^T (m - p)
    if np.isnan(local).all(axis=(0, 2)).any():
        raise GaitAnalogyError("a marker is never seen, so it cannot be placed on the skeleton")
    return np.nanmedian(local, axis=0)


def place(local: np.ndarray, bones: np.ndarray, segment: np.ndarray) -> np.ndarray:
    """World positions (frames, markers, 3) of markers at ``local`` offsets on ``bones``."""
    frames = bones[:, segment]
    return np.einsum("fmij,mj->fmi", frames[..., :3, :3], local) + frames[..., :3, 3]
