"""ezc3d in a child process, so that a file that kills the C++ reader cannot kill Blender.

The importer parses the header and parameters itself (:mod:`c3d_parameters`, pure Python, in
Blender's process) and starts this child only for a file its own reader refuses (header and
parameters disagree) or when asked for ezc3d. Run isolated and without ``site`` (``python -I
-S``), it is imported by name and its :func:`run` called (from its bytecode cache, where
running it by path would compile it each time); the host hands its own ``sys.path`` over in
``GAIT_C3D_SYS_PATH``, added to this one for ezc3d. It reads SOURCE and writes to stdout, with
:func:`marshal.dump`, a dict of

- ``points``: ``(shape, bytes)`` of a (frames, markers, 3) float32 array in this machine's byte
  order, coordinates in the file's units, NaN at gaps;
- ``parameters``: the groups the importer uses, ``{GROUP: {NAME: [values in file order]}}``.

Exit status 0 on success; 3 with a one-line reason on stderr when ezc3d cannot read the file.
Nothing of ``gait_analogy`` is imported, so that it runs in any Python.
"""

import marshal
import sys

try:  # the builtin module behind os, imported at start where os is not
    import posix as _system
except ImportError:  # Windows
    import nt as _system

EXIT_UNREADABLE = 3
# Groups the importer reads; the rest (analog channels, force plates) are not transferred.
GROUPS = ("POINT", "TRIAL", "EVENT", "SUBJECTS", "SUBJECT", "PROCESSING", "MANUFACTURER")


class Unreadable(Exception):
    """ezc3d cannot read the file; the message says why."""


def _limit_memory(size):
    """Cap this process's address space (where the OS allows) so that a corrupted count
    cannot make ezc3d take the machine's memory: 4 GiB or 64 times the file, if more."""
    try:
        import resource
    except ImportError:  # Windows
        return
    limit = max(4 << 30, 64 * size)
    try:
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    except (ValueError, OSError):  # a lower hard limit, or macOS, which does not enforce it
        return


def read_ezc3d(path):
    """Read ``path`` with ezc3d: the dict of the module docstring."""
    import os

    sys.path.extend(p for p in os.environ.get("GAIT_C3D_SYS_PATH", "").split(os.pathsep) if p)
    import ezc3d
    import numpy as np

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
                group[name.upper()] = [str(v).rstrip(" \x00") for v in value]
    return {"points": (points.shape, points.tobytes()), "parameters": parameters}


def main(argv):
    source, = argv
    # the answer goes to the stdout this process was given; whatever ezc3d prints goes to
    # stderr with the rest
    answer = open(_system.dup(1), "wb")
    _system.dup2(2, 1)
    try:
        _limit_memory(_system.stat(source).st_size)
        meta = read_ezc3d(source)
    except (Unreadable, OSError, MemoryError) as error:
        print(str(error).replace("\n", " "), file=sys.stderr)
        return EXIT_UNREADABLE
    with answer:
        answer.write(marshal.dumps(meta))
    return 0


def run(argv):
    """:func:`main`, then the end of this process (a normal exit, which writes the C++
    library's buffered output)."""
    sys.exit(main(argv))


if __name__ == "__main__":
    run(sys.argv[1:])
