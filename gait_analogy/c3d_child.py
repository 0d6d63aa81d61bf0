"""The C3D readers, run in a child process so that a file that kills a reader cannot kill Blender.

Run by path, ``python -P c3d_child.py BACKEND SOURCE TARGET`` (``-P`` keeps this folder, with
its ``c3d.py``, off ``sys.path`` so that ``import c3d`` finds the package): reads the C3D file
SOURCE and writes two files:

- TARGET, an ``.npy`` array: the points, (frames, markers, 3) float32 coordinates in the
  file's units, NaN at gaps (a negative residual word or a non-finite coordinate). float32
  loses nothing: float storage is float32, and integer storage has 16 bits times POINT:SCALE.
  A plain array file, written and read without a copy (an ``.npz`` archive costs a copy and a
  checksum of the whole array at each end);
- TARGET with ``.json`` added: the metadata, with ``header`` (the raw header: processor,
  frame numbers, rate, header events, frames the data section has room for), ``parameters``
  (the groups the importer uses, ``{GROUP: {NAME: [values in file order]}}``) and ``reader``
  (the backend that read it).

BACKEND is ``c3d`` (the pure-Python ``c3d`` package for parameters, numpy for the data
section), ``ezc3d`` or ``auto`` (``c3d``, then ezc3d for a file the ``c3d`` package refuses,
such as one whose header and parameters disagree). The ``c3d`` path goes first because it is
2 to 4 times faster than ezc3d on long captures, has no 65,535-frame limit (ezc3d 1.7.2 stops
there) and reads Intel, DEC and MIPS files. Exit status 0 on success; 3 with a one-line reason
on stderr when no backend can read the file; each refusal is printed to stderr as it happens,
so that the parent can tell what was tried if ezc3d then dies. Only numpy and the backend are
imported, never the rest of ``gait_analogy``, so that the script runs by path in any Python
that has them.
"""

import json
import struct
import sys
import warnings
from pathlib import Path

import numpy as np

EXIT_UNREADABLE = 3
EZC3D_MAX_FRAMES = 65535
PROCESSORS = {84: "intel", 85: "dec", 86: "mips"}
# Groups the importer reads; the rest (analog channels, force plates) are not transferred.
GROUPS = ("POINT", "TRIAL", "EVENT", "SUBJECTS", "SUBJECT", "PROCESSING", "MANUFACTURER")


class Unreadable(Exception):
    """The file cannot be read by this backend; the message says why."""


def _dec_float(raw):
    """Decode 4-byte DEC (VAX F) floats held in ``raw`` bytes; returns float32 values."""
    data = np.frombuffer(raw, dtype=np.uint8).reshape(-1, 4)
    swapped = np.ascontiguousarray(data[:, [2, 3, 0, 1]]).view("<f4").ravel()
    return swapped / np.float32(4.0)


def _floats(raw, processor):
    if processor == "dec":
        return _dec_float(raw)
    return np.frombuffer(raw, dtype=">f4" if processor == "mips" else "<f4")


def read_header(path):
    """The raw 512-byte header of ``path`` as a dict, with the processor of the parameter section.

    Frame numbers are as stored (1-based); ``data_frames`` is the number of whole frames the
    bytes after the data block's start can hold (points and analog samples).
    """
    with open(path, "rb") as handle:
        head = handle.read(512)
        if len(head) < 512 or head[1] != 0x50:
            raise Unreadable("it does not start with a C3D header (byte 2 must be 0x50)")
        parameter_block = head[0]
        if parameter_block < 2:
            raise Unreadable(f"the header points to parameter block {parameter_block}")
        handle.seek((parameter_block - 1) * 512)
        section = handle.read(4)
        handle.seek(0, 2)
        size = handle.tell()
    if len(section) < 4 or section[3] not in PROCESSORS:
        raise Unreadable("the parameter section does not name an Intel, DEC or MIPS processor")
    processor = PROCESSORS[section[3]]
    order = ">" if processor == "mips" else "<"
    words = struct.unpack(order + "HHHHHHHHHHHH", head[:24])
    point_count, analog_count, first, last = words[1], words[2], words[3], words[4]
    scale = float(_floats(head[12:16], processor)[0])
    data_block = words[8]
    rate = float(_floats(head[20:24], processor)[0])
    event_count = min(struct.unpack(order + "H", head[300:302])[0], 18)
    times = _floats(head[304:304 + 4 * event_count], processor)
    flags = head[376:376 + event_count]
    events = [
        (head[396 + 4 * i: 400 + 4 * i].decode("latin-1").strip(" \x00"), float(times[i]))
        for i in range(event_count)
        if flags[i] and np.isfinite(times[i])
    ]
    word = 4 if scale < 0 else 2
    frame_bytes = (4 * point_count + analog_count) * word
    data_bytes = size - (max(data_block, 1) - 1) * 512
    return {
        "processor": processor,
        "parameter_block": parameter_block,
        "point_count": point_count,
        "analog_count": analog_count,
        "first_frame": first,
        "last_frame": last,
        "scale": scale,
        "data_block": data_block,
        "rate": rate,
        "events": events,
        "data_frames": max(data_bytes, 0) // frame_bytes if frame_bytes else 0,
    }


def check_parameter_section(path, header):
    """Walk the parameter section and raise Unreadable where an entry does not fit in the file.

    ezc3d trusts a parameter's dimensions: a corrupted one makes it allocate gigabytes (12 GB
    and 13 s for c3d.org's bad_parameter_section.c3d) before it gives up. Checked here first,
    a corrupt section costs nothing. An entry may run past the section's declared block count
    (Dance.c3d's does) but not past the data section or the end of the file.
    """
    order = ">" if header["processor"] == "mips" else "<"
    first = (header["parameter_block"] - 1) * 512
    with open(path, "rb") as handle:
        handle.seek(first)
        blocks = handle.read(4)[2]
        ends = [512 * blocks]
        if header["data_block"] > header["parameter_block"]:
            ends.append((header["data_block"] - header["parameter_block"]) * 512)
        handle.seek(first)
        section = handle.read(max(ends))
    position = 4
    while position + 4 <= len(section):
        where = f"the parameter section is corrupt at byte {first + position}"
        length, group = struct.unpack("bb", section[position: position + 2])
        if length == 0 or group == 0:
            return
        name_end = position + 2 + abs(length)
        if name_end + 2 > len(section):
            raise Unreadable(f"{where}: a name runs past the section")
        step, = struct.unpack(order + "h", section[name_end: name_end + 2])
        body = name_end + 2
        if group > 0:
            if body + 2 > len(section):
                raise Unreadable(f"{where}: a parameter runs past the section")
            kind, ndims = struct.unpack("bB", section[body: body + 2])
            if kind not in (-1, 1, 2, 4) or ndims > 7:
                raise Unreadable(f"{where}: a parameter has type {kind} and {ndims} dimensions")
            dims = section[body + 2: body + 2 + ndims]
            size = abs(kind) * int(np.prod([int(d) for d in dims], dtype=np.int64))
            if body + 2 + ndims + size > len(section):
                raise Unreadable(f"{where}: a parameter declares {size} bytes, more than the "
                                 "section holds")
        if step == 0:
            return
        if step < 2:
            raise Unreadable(f"{where}: an entry points backwards")
        position = body + step - 2


def _limit_memory(size):
    """Cap this process's address space (where the OS allows) so that a corrupted count
    cannot make a reader take the machine's memory: 4 GiB or 64 times the file, if more."""
    try:
        import resource
    except ImportError:  # Windows
        return
    limit = max(4 << 30, 64 * size)
    try:
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    except (ValueError, OSError):  # a lower hard limit, or macOS, which does not enforce it
        return


def _clean(text):
    return str(text).rstrip(" \x00")


def read_ezc3d(path):
    """Points (frames, markers, 3) float32 and parameters read by ezc3d."""
    import ezc3d

    try:
        capture = ezc3d.c3d(str(path), extract_forceplat_data=False)
    except Exception as error:  # ezc3d raises RuntimeError, ValueError, OSError, ...
        raise Unreadable(f"ezc3d: {error}") from None
    data = capture["data"]
    points = np.asarray(data["points"])[:3].transpose(2, 1, 0).astype(np.float32)
    residuals = np.asarray(data["meta_points"]["residuals"])[0].T
    points[residuals < 0] = np.nan
    parameters = {}
    for group_name in capture["parameters"]:
        if group_name.upper() not in GROUPS:
            continue
        group = parameters.setdefault(group_name.upper(), {})
        for name, parameter in capture["parameters"][group_name].items():
            if name.startswith("__"):
                continue
            value = parameter["value"]
            if isinstance(value, np.ndarray):
                group[name.upper()] = value.ravel(order="F").tolist()
            else:
                group[name.upper()] = [_clean(v) for v in value]
    return points, parameters


def _c3d_values(parameter):
    size = parameter.bytes_per_element
    if size == -1:
        return [_clean(v) for v in np.ravel(parameter.string_array)]
    if 0 in parameter.dimensions:
        return []
    if size == 4:
        return parameter.float_array.ravel().tolist() if parameter.dimensions else [
            float(parameter.float_value)]
    dtype = parameter._dtypes.int8 if size == 1 else parameter._dtypes.int16
    return np.frombuffer(parameter.bytes, dtype=dtype).astype(np.int64).tolist()


def read_c3d_package(path, header):
    """Points (frames, markers, 3) float32 and parameters: the ``c3d`` package parses the header
    and parameters, numpy decodes the data section in one pass (any length, Intel, DEC or
    MIPS)."""
    import c3d

    with open(path, "rb") as handle, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            reader = c3d.Reader(handle)
            # The package gives header and parameter words in their file dtype (uint16), where
            # numpy 2 keeps arithmetic (NEP 50) and overflows: sizes are Python ints from here.
            markers = int(reader.point_used)
            scale = float(reader.point_scale)
            analog_words = int(reader.analog_used) * int(reader.analog_per_frame)
            declared = int(reader.last_frame) - int(reader.first_frame) + 1
            data_block = int(reader.header.data_block)
            parameters = {}
            for group_name, group in reader.group_items():
                if not isinstance(group_name, str) or group_name.upper() not in GROUPS:
                    continue
                target = parameters.setdefault(group_name.upper(), {})
                for name, parameter in group.param_items():
                    target[name.upper()] = _c3d_values(parameter)
        except Exception as error:  # the package asserts, raises struct.error, ValueError, ...
            raise Unreadable(f"c3d package: {error}") from None
        word = 4 if scale < 0 else 2
        frame_words = 4 * markers + analog_words
        start = (data_block - 1) * 512
        handle.seek(0, 2)
        room = max(handle.tell() - start, 0) // (frame_words * word) if frame_words else 0
        frames = max(min(declared, room), 0)
        handle.seek(start)
        raw = handle.read(frames * frame_words * word)
    processor = header["processor"]
    if word == 4:
        table = _floats(raw, processor).reshape(frames, frame_words)[:, : 4 * markers]
        table = table.reshape(frames, markers, 4)
        with np.errstate(invalid="ignore"):
            invalid = ~np.isfinite(table[..., 3]) | (table[..., 3] <= -1)
        points = table[..., :3].astype(np.float32)
    else:
        dtype = ">i2" if processor == "mips" else "<i2"
        table = np.frombuffer(raw, dtype=dtype).reshape(frames, frame_words)[:, : 4 * markers]
        table = table.reshape(frames, markers, 4)
        invalid = table[..., 3] < 0
        # int16 times a float32 scale, rounded once: as exact as float64 then float32
        points = table[..., :3].astype(np.float32)
        points *= np.float32(abs(scale))
    points[invalid | ~all_finite(points)] = np.nan
    return points, parameters


def all_finite(points):
    """(..., 3) coordinates -> (...) bool, True where all three are finite (axis by axis: 8
    times faster than ``np.isfinite(points).all(axis=-1)`` over a length-3 axis)."""
    return np.isfinite(points[..., 0]) & np.isfinite(points[..., 1]) & np.isfinite(points[..., 2])


ORDER = {"auto": ("c3d", "ezc3d"), "c3d": ("c3d",), "ezc3d": ("ezc3d",)}


def read(path, backend):
    """Read ``path`` with ``backend``; returns (points, meta) as written to the archive."""
    if backend not in ORDER:
        raise Unreadable(f"unknown backend {backend!r}")
    header = read_header(path)
    check_parameter_section(path, header)
    reasons = []
    for name in ORDER[backend]:
        try:
            if name == "c3d":
                points, parameters = read_c3d_package(path, header)
            else:
                points, parameters = read_ezc3d(path)
                if len(points) >= EZC3D_MAX_FRAMES and header["data_frames"] > len(points):
                    raise Unreadable(f"ezc3d: it reads at most {EZC3D_MAX_FRAMES} frames")
        except Unreadable as error:
            reasons.append(str(error))
            print(error, file=sys.stderr, flush=True)
            continue
        return points, {"header": header, "parameters": parameters, "reader": name}
    raise Unreadable("; ".join(reasons))


def main(argv):
    backend, source, target = argv
    try:
        _limit_memory(Path(source).stat().st_size)
        points, meta = read(Path(source), backend)
    except (Unreadable, OSError, MemoryError) as error:
        print(str(error).replace("\n", " "), file=sys.stderr)
        return EXIT_UNREADABLE
    np.save(target, np.ascontiguousarray(points, dtype=np.float32), allow_pickle=False)
    with open(f"{target}.json", "w", encoding="utf-8") as handle:
        json.dump(meta, handle)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
