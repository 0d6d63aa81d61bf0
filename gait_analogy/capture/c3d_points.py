"""The data section of a C3D file decoded with numpy, where the parameters say it is.

:func:`c3d_parameters.data_layout` checks the header and parameters and says where the points
are (offset, frames, markers, words per frame, word size, scale, processor); this module
reads those bytes in one call and decodes them in one pass. A layout that does not fit the file
(it changed since the child read it) is an error, never a crash.
"""

import numpy as np


def all_finite(points):
    """(..., 3) coordinates -> (...) bool, True where all three are finite (axis by axis: 8
    times faster than ``np.isfinite(points).all(axis=-1)`` over a length-3 axis)."""
    return np.isfinite(points[..., 0]) & np.isfinite(points[..., 1]) & np.isfinite(points[..., 2])


def _dec_float(raw):
    """4-byte DEC (VAX F) floats held in the uint8 array ``raw`` -> float32 values."""
    data = raw.reshape(-1, 4)
    swapped = np.ascontiguousarray(data[:, [2, 3, 0, 1]]).view("<f4").ravel()
    return swapped / np.float32(4.0)


def decode_points(path, layout):
    """Points of the C3D file ``path`` at ``layout`` (``data_layout``'s): (frames, markers,
    3) float32 in the file's units, NaN where the residual word is negative (-1 and below for
    float storage) or a coordinate is not finite. Raises ValueError when the file is shorter
    than the layout."""
    frames, markers = int(layout["frames"]), int(layout["markers"])
    frame_words, word = int(layout["frame_words"]), int(layout["word"])
    count = frames * frame_words * word
    raw = np.fromfile(path, dtype=np.uint8, count=count, offset=int(layout["offset"]))
    if len(raw) != count:
        raise ValueError(f"the data section holds {len(raw)} bytes, not the {count} read before")
    with np.errstate(all="ignore"):  # any bytes may stand where a float is read
        return _decode(raw, layout["processor"], frames, markers, frame_words, word,
                       layout["scale"])


def _decode(raw, processor, frames, markers, frame_words, word, scale):
    if word == 4:
        if processor == "dec":
            values = _dec_float(raw)
        else:
            values = raw.view(">f4" if processor == "mips" else "<f4")
        table = values.reshape(frames, frame_words)[:, : 4 * markers].reshape(frames, markers, 4)
        invalid = ~np.isfinite(table[..., 3]) | (table[..., 3] <= -1)
        points = table[..., :3].astype(np.float32)
    else:
        values = raw.view(">i2" if processor == "mips" else "<i2")
        table = values.reshape(frames, frame_words)[:, : 4 * markers].reshape(frames, markers, 4)
        invalid = table[..., 3] < 0
        # int16 times a float32 scale, rounded once: as exact as float64 then float32
        points = table[..., :3].astype(np.float32)
        points *= np.float32(abs(scale))
    points[invalid | ~all_finite(points)] = np.nan
    return points
