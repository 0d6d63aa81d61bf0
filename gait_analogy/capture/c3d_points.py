"""The data section of a C3D file decoded with numpy, where the parameters say it is.

:func:`c3d_parameters.data_layout` checks the header and parameters and says where the points
are (offset, frames, markers, words per frame, word size, scale, processor); this module
reads those bytes a block of frames at a time into one buffer and decodes each block into the
points (the block stays in the processor's cache, and no copy of the whole data section is
made). A layout that does not fit the file (it changed since the child read it) is an error,
never a crash.
"""

import numpy as np

BLOCK_BYTES = 1 << 20  # the bytes of whole frames read and decoded at a time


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
    frame_bytes = frame_words * word
    points = np.empty((frames, markers, 3), dtype=np.float32)
    step = max(BLOCK_BYTES // max(frame_bytes, 1), 1)
    block = np.empty(min(step, frames) * frame_bytes, dtype=np.uint8)
    with open(path, "rb") as file, np.errstate(all="ignore"):  # any bytes may stand anywhere
        file.seek(int(layout["offset"]))
        for start in range(0, frames, step):
            count = min(step, frames - start)
            raw = block[: count * frame_bytes]
            read = file.readinto(raw)
            if read != len(raw):
                raise ValueError(f"the data section holds {start * frame_bytes + read} bytes, "
                                 f"not the {frames * frame_bytes} read before")
            _decode(points[start: start + count], raw, layout["processor"], markers,
                    frame_words, word, layout["scale"])
    return points


def _decode(points, raw, processor, markers, frame_words, word, scale):
    """Decode the frames held in ``raw`` into ``points`` (frames, markers, 3)."""
    frames = len(points)
    if word == 4:
        if processor == "dec":
            values = _dec_float(raw)
        else:
            values = raw.view(">f4" if processor == "mips" else "<f4")
        table = values.reshape(frames, frame_words)[:, : 4 * markers].reshape(frames, markers, 4)
        invalid = ~np.isfinite(table[..., 3]) | (table[..., 3] <= -1)
        points[...] = table[..., :3]
    else:
        values = raw.view(">i2" if processor == "mips" else "<i2")
        table = values.reshape(frames, frame_words)[:, : 4 * markers].reshape(frames, markers, 4)
        invalid = table[..., 3] < 0
        # int16 times a float32 scale, rounded once: as exact as float64 then float32
        points[...] = table[..., :3]
        points *= np.float32(abs(scale))
    points[invalid | ~all_finite(points)] = np.nan
