"""Atomic file writes: a temporary file beside the target, fsync, rename (POSIX atomic)."""

import os


def fsync_dir(d):
    """fsync a directory (after a rename in it), ignoring file systems that refuse."""
    try:
        fd = os.open(d, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def atomic_write(path, write):
    """Write ``path`` atomically with ``write(file)``: ``<path>.tmp``, fsync, rename."""
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        write(f)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def atomic_write_bytes(path, payload):
    """Write ``payload`` to ``path`` atomically: ``<path>.tmp``, fsync, rename."""
    atomic_write(path, lambda f: f.write(payload))
