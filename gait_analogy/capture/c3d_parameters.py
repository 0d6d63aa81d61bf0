"""The header and parameter section of a C3D file, parsed in pure Python (standard library).

:func:`read_header` and :func:`parameter_section` read what the importer needs, and
:func:`data_layout` says where the points are once header and parameters agree. Nothing here
runs C code over the file's bytes (``struct`` unpacks slices whose lengths are checked first),
so a corrupt file can only raise :class:`Unreadable` or another Python exception, never end the
process: it runs in Blender's own process, where it costs 0.1 to 0.2 ms. Only ezc3d, a C++
library, reads in a child process (:mod:`c3d_child`), and only files parsed here first.
"""

import math
import struct

PROCESSORS = {84: "intel", 85: "dec", 86: "mips"}
# Entries (groups and parameters) a parameter section may hold: real files hold hundreds; a
# corrupt one of 7-byte entries could hold millions, each a few hundred bytes of Python objects.
MAX_ENTRIES = 100_000


class Unreadable(Exception):
    """The file cannot be read by this backend; the message says why."""


def _floats(raw, processor):
    """4-byte floats of ``processor`` ("intel", "dec" or "mips") in ``raw`` -> list of float.

    DEC (VAX F) floats are IEEE floats with their 16-bit halves swapped, times 4."""
    count = len(raw) // 4
    if processor == "mips":
        return list(struct.unpack(f">{count}f", raw[: 4 * count]))
    if processor == "dec":
        swapped = b"".join(raw[i + 2: i + 4] + raw[i: i + 2] for i in range(0, 4 * count, 4))
        return [value / 4.0 for value in struct.unpack(f"<{count}f", swapped)]
    return list(struct.unpack(f"<{count}f", raw[: 4 * count]))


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
    scale = _floats(head[12:16], processor)[0]
    data_block = words[8]
    rate = _floats(head[20:24], processor)[0]
    event_count = min(struct.unpack(order + "H", head[300:302])[0], 18)
    times = _floats(head[304:304 + 4 * event_count], processor)
    flags = head[376:376 + event_count]
    events = [
        (head[396 + 4 * i: 400 + 4 * i].decode("latin-1").strip(" \x00"), times[i])
        for i in range(event_count)
        if flags[i] and math.isfinite(times[i])
    ]
    word = 4 if scale < 0 else 2
    frame_bytes = (4 * point_count + analog_count) * word
    data_bytes = size - (max(data_block, 1) - 1) * 512
    return {
        "processor": processor,
        "parameter_block": parameter_block,
        "point_count": point_count,
        "analog_count": analog_count,
        "analog_per_frame": words[9],
        "first_frame": first,
        "last_frame": last,
        "scale": scale,
        "data_block": data_block,
        "rate": rate,
        "events": events,
        "data_frames": max(data_bytes, 0) // frame_bytes if frame_bytes else 0,
    }


def _text(raw):
    """Bytes of a name or string value -> str: UTF-8, else Latin-1; trailing blanks removed."""
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")
    return text.rstrip(" \x00")


def _values(kind, dims, raw, processor):
    """A parameter's values in file order: strings for type -1 (the first dimension is their
    length), int for types 1 and 2 (signed), float for type 4."""
    if kind == -1:
        if not dims:
            return []
        length = dims[0]
        return [_text(raw[i: i + length]) for i in range(0, len(raw), length)] if length else []
    if kind == 4:
        return _floats(raw, processor)
    order = ">" if processor == "mips" else "<"
    code = "b" if kind == 1 else "h"
    return list(struct.unpack(f"{order}{len(raw) // kind}{code}", raw))


def parameter_section(path, header):
    """Walk the parameter section: ``{GROUP: {NAME: [values]}}`` (names upper case), or
    Unreadable where an entry does not fit in the file.

    ezc3d trusts a parameter's dimensions: a corrupted one makes it allocate gigabytes (12 GB
    and 13 s for c3d.org's bad_parameter_section.c3d) before it gives up. Walked here first,
    a corrupt section costs nothing. An entry may run past the section's declared block count
    (Dance.c3d's does) but not past the data section or the end of the file, and a section
    holds at most MAX_ENTRIES entries.
    """
    processor = header["processor"]
    order = ">" if processor == "mips" else "<"
    first = (header["parameter_block"] - 1) * 512
    with open(path, "rb") as handle:
        handle.seek(first)
        blocks = handle.read(4)[2]
        ends = [512 * blocks]
        if header["data_block"] > header["parameter_block"]:
            ends.append((header["data_block"] - header["parameter_block"]) * 512)
        handle.seek(first)
        section = handle.read(max(ends))
    names, entries = {}, []
    position, count = 4, 0
    while position + 4 <= len(section):
        where = f"the parameter section is corrupt at byte {first + position}"
        length, group = struct.unpack("bb", section[position: position + 2])
        if length == 0 or group == 0:
            break
        count += 1
        if count > MAX_ENTRIES:
            raise Unreadable(f"{where}: it holds more than {MAX_ENTRIES} entries")
        name_end = position + 2 + abs(length)
        if name_end + 2 > len(section):
            raise Unreadable(f"{where}: a name runs past the section")
        name = _text(section[position + 2: name_end]).upper()
        step, = struct.unpack(order + "h", section[name_end: name_end + 2])
        body = name_end + 2
        if group < 0:
            names[-group] = name
        else:
            if body + 2 > len(section):
                raise Unreadable(f"{where}: a parameter runs past the section")
            kind, ndims = struct.unpack("bB", section[body: body + 2])
            if kind not in (-1, 1, 2, 4) or ndims > 7:
                raise Unreadable(f"{where}: a parameter has type {kind} and {ndims} dimensions")
            dims = list(section[body + 2: body + 2 + ndims])
            start = body + 2 + ndims
            size = abs(kind) * math.prod(dims)
            if start + size > len(section):
                raise Unreadable(f"{where}: a parameter declares {size} bytes, more than the "
                                 "section holds")
            entries.append((group, name, kind, dims, section[start: start + size]))
        if step == 0:
            break
        if step < 2:
            raise Unreadable(f"{where}: an entry points backwards")
        position = body + step - 2
    parameters = {}
    for group, name, kind, dims, raw in entries:
        if group in names:
            parameters.setdefault(names[group], {})[name] = _values(kind, dims, raw, processor)
    return parameters


def _first(parameters, group, name, default):
    values = parameters.get(group, {}).get(name, [])
    return values[0] if values and not isinstance(values[0], str) else default


def data_layout(header, parameters):
    """Where the points are (see the module docstring), once header and parameters are found to
    agree on the point count, scale, rate and analog samples; else Unreadable."""
    rate = _first(parameters, "POINT", "RATE", header["rate"])
    checks = (
        ("point count", header["point_count"],
         _first(parameters, "POINT", "USED", header["point_count"]) % 65536),
        ("scale factor", header["scale"], _first(parameters, "POINT", "SCALE", header["scale"])),
        ("frame rate", header["rate"], rate),
    )
    if "ANALOG" in parameters:
        analog_rate = _first(parameters, "ANALOG", "RATE", 0.0)
        per_frame = analog_rate / rate if rate else 0.0
        used = _first(parameters, "ANALOG", "USED", 0) % 65536
        checks += (("analog rate", header["analog_per_frame"], per_frame),
                   ("analog count", header["analog_count"], used * header["analog_per_frame"]))
    for what, in_header, in_parameters in checks:
        if in_header != in_parameters:
            raise Unreadable(f"inconsistent {what}: {in_header} in the header, "
                             f"{in_parameters} in the parameters")
    return {
        "offset": (max(header["data_block"], 1) - 1) * 512,
        "frames": header["data_frames"],
        "markers": header["point_count"],
        "frame_words": 4 * header["point_count"] + header["analog_count"],
        "word": 4 if header["scale"] < 0 else 2,
        "scale": header["scale"],
        "processor": header["processor"],
    }
