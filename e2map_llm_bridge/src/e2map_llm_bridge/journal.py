"""Version-2 E2Map directories: the header's file list and checksums, and the experience journal (e2map_core's
``io/experience_journal.hpp``; format: ``e2map_core/e2map_core/doc/e2map_format.md``).

One line per accepted event: ``<crc32 of payload, 8 hex> <payload>\\n``, the payload a
one-line YAML flow mapping (seq, stamp, frame, x, y, score, object, cells, before, after).
A torn last line (cut, or its checksum wrong) is dropped with a warning, as e2map_core
does; a damaged line before the last raises :class:`MapFormatError` naming the file.
"""

import os
import zlib

import numpy as np
import yaml

from .errors import MapFormatError


def _parse(line):
    """The record of one line (without its newline), or the problem as a string."""
    if len(line) < 10 or line[8:9] != b" ":
        return "not a journal record"
    payload = line[9:]
    if "%08x" % zlib.crc32(payload) != line[:8].decode("ascii", "replace"):
        return "checksum mismatch"
    try:
        p = yaml.safe_load(payload.decode("utf-8"))
        cells = np.asarray(p["cells"], dtype=np.int64)
        before = np.asarray(p["before"], dtype=np.float32).reshape(-1, 3)
        after = np.asarray(p["after"], dtype=np.float32).reshape(-1, 3)
        if before.shape[0] != cells.size or after.shape[0] != cells.size:
            return "before/after must hold 3 numbers per cell"
        rec = dict(p, seq=int(p["seq"]), cells=cells, before=before, after=after)
    except (yaml.YAMLError, UnicodeDecodeError, KeyError, TypeError, ValueError) as e:
        return "malformed payload (%s)" % e
    return rec


def read_journal(path, first_seq):
    """(records, valid_bytes, warning) of a journal whose first record has seq ``first_seq``;
    a missing file is an empty journal. Each record is a dict with ``seq``, ``stamp``,
    ``frame``, ``x``, ``y``, ``score``, ``object``, ``cells`` (int64 [n]), ``before`` and
    ``after`` (float32 [n, 3])."""
    if not os.path.isfile(path):
        return [], 0, ""
    with open(path, "rb") as f:
        data = f.read()
    records, pos, line_no = [], 0, 0
    while pos < len(data):
        line_no += 1
        nl = data.find(b"\n", pos)
        last = nl < 0 or nl + 1 == len(data)
        rec = "cut before its end" if nl < 0 else _parse(data[pos:nl])
        if isinstance(rec, str):
            if last:
                warning = "%s: torn last record (line %d, %s) dropped" % (path, line_no, rec)
                return records, pos, warning
            raise MapFormatError("%s: damaged record at line %d (%s)" % (path, line_no, rec))
        if rec["seq"] != first_seq + len(records):
            raise MapFormatError(
                "%s: record at line %d has seq %d, expected %d (duplicated or lost record)"
                % (path, line_no, rec["seq"], first_seq + len(records))
            )
        records.append(rec)
        pos = nl + 1
    return records, pos, ""


PLAIN_NAMES = {
    "occupancy_yaml": "occupancy.yaml",
    "occupancy_pgm": "occupancy.pgm",
    "emotion": "emotion.npy",
    "emotion_cells": "emotion_cells.npy",
    "features": "features.npy",
    "feature_cells": "feature_cells.npy",
    "labels": "labels.npy",
}


def _file_crc(path):
    crc, size = 0, 0
    with open(path, "rb") as f:
        while True:
            block = f.read(1 << 20)
            if not block:
                return crc, size
            crc, size = zlib.crc32(block, crc), size + len(block)


def check_generation(directory, hp, h):
    """A version-2 header: its checksum line, its file list, every listed file's size and CRC-32."""
    with open(hp, "rb") as f:
        text = f.read()
    start = text.rfind(b"\n", 0, max(len(text) - 1, 0)) + 1
    last = text[start:]
    if last.startswith(b'checksum: "'):  # a header edited by hand has none: not checked
        if not (len(last) == 21 and last.endswith(b'"\n')):
            raise MapFormatError("%s: damaged header (its checksum line is cut or malformed)" % hp)
        if last[11:19].decode("ascii", "replace") != "%08x" % zlib.crc32(text[:start]):
            raise MapFormatError("%s: damaged header (checksum mismatch)" % hp)
    files = h.get("files")
    if not isinstance(files, dict) or not all(isinstance(v, dict) for v in files.values()):
        raise MapFormatError("%s: 'files' must map each part to {name, bytes, crc32}" % hp)
    for role, e in files.items():
        if role not in PLAIN_NAMES or "/" in str(e.get("name", "/")):
            raise MapFormatError("%s: bad entry %r in 'files'" % (hp, role))
        path = os.path.join(directory, str(e["name"]))
        if not os.path.isfile(path):
            raise MapFormatError("%s: file missing (listed in e2map.yaml)" % path)
        crc, size = _file_crc(path)
        if size != int(e.get("bytes", -1)) or "%08x" % crc != str(e.get("crc32")):
            raise MapFormatError("%s: damaged file (size or checksum differs from e2map.yaml)" % path)


def replay_journal(directory, h, emotion_cells, emotion):
    """Applies a version-2 map's journal to ``emotion`` in place; the E2Map fields it sets."""
    if h.get("version") != 2:
        return {}
    events = int(h.get("events") or 0)
    out = {"generation": int(h.get("generation") or 0), "events": events}
    name = h.get("journal") or ""
    if not name:
        return out
    path = os.path.join(directory, str(name))
    records, _, warning = read_journal(path, events + 1)
    for r in records:
        k = np.searchsorted(emotion_cells, r["cells"])
        ok = k < emotion_cells.size
        if not ok.all() or not np.array_equal(emotion_cells[k], r["cells"]):
            raise MapFormatError("%s: event %d names a cell without a Gaussian" % (path, r["seq"]))
        if not np.array_equal(emotion[k], r["before"]):
            raise MapFormatError("%s: event %d does not follow the map" % (path, r["seq"]))
        emotion[k] = r["after"]
    out.update(events=events + len(records), journal_records=len(records), journal_warning=warning)
    return out
