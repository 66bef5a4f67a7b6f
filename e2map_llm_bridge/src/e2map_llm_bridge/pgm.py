"""8-bit PGM images (binary P5 and ASCII P2), as map_server reads and writes them."""

import numpy as np

from .atomic import atomic_write_bytes
from .errors import MapFormatError


def parse_pgm_header(data, path):
    """The header of a binary (P5) or ASCII (P2) PGM held in the bytes ``data``, '#' comments
    skipped: (magic, cols, rows, maxval, offset of the first pixel byte). ``path`` only names the
    file in errors; MapFormatError on a wrong magic or a missing or non-integer header field."""
    magic = data[:2]
    if magic not in (b"P5", b"P2"):
        raise MapFormatError("%s is not a PGM file (magic %r)" % (path, magic))
    tokens = []
    pos = 2
    while len(tokens) < 3:
        while pos < len(data) and data[pos : pos + 1].isspace():
            pos += 1
        if pos < len(data) and data[pos : pos + 1] == b"#":
            while pos < len(data) and data[pos : pos + 1] not in (b"\n", b"\r"):
                pos += 1
            continue
        start = pos
        while pos < len(data) and not data[pos : pos + 1].isspace():
            pos += 1
        if start == pos:
            raise MapFormatError("%s: truncated PGM header" % path)
        try:
            tokens.append(int(data[start:pos]))
        except ValueError:
            raise MapFormatError("%s: bad PGM header token %r" % (path, data[start:pos]))
    cols, rows, maxval = tokens
    return magic, cols, rows, maxval, pos + 1  # the single whitespace after maxval


def read_pgm(path):
    """A binary (P5) or ASCII (P2) 8-bit PGM as uint8 [rows, cols] (first row = top)."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except (IOError, OSError) as e:
        raise MapFormatError("cannot read %s: %s" % (path, e))
    magic, cols, rows, maxval, pos = parse_pgm_header(data, path)
    if cols <= 0 or rows <= 0 or not (0 < maxval < 256):
        raise MapFormatError("%s: unsupported PGM size %dx%d maxval %d (8-bit only)" % (path, cols, rows, maxval))
    if magic == b"P5":
        body = np.frombuffer(data, dtype=np.uint8, count=-1, offset=pos) if pos <= len(data) else np.zeros(0, np.uint8)
        if body.size < rows * cols:
            raise MapFormatError("%s: PGM data truncated (%d of %d bytes)" % (path, body.size, rows * cols))
        return body[: rows * cols].reshape(rows, cols).copy()
    values = data[pos:].split()
    if len(values) < rows * cols:
        raise MapFormatError("%s: PGM data truncated" % path)
    return np.array([int(v) for v in values[: rows * cols]], dtype=np.uint8).reshape(rows, cols)


def write_pgm(path, image):
    """Write uint8 [rows, cols] as binary PGM (atomic)."""
    image = np.ascontiguousarray(image, dtype=np.uint8)
    header = ("P5\n%d %d\n255\n" % (image.shape[1], image.shape[0])).encode("ascii")
    atomic_write_bytes(path, header + image.tobytes())
