"""Version-2 maps in Python: the generation's checksums and the experience journal.

``data/journal_map`` was written by e2map_core's MapStore (the test map of its gtests with
five events: one in the snapshot, four in the journal); ``journal_map_expected_emotion.npy``
is the emotion e2map_core saves for that map after the events. The corpus test damages
every file of the map in many ways: the reader must raise MapFormatError naming the file or
load the map (an earlier state of it only for a damaged journal: a torn tail dropped), never
anything else.
"""

import os
import random
import shutil

import numpy as np
import pytest

from e2map_llm_bridge.e2map_io import load_e2map
from e2map_llm_bridge.errors import MapFormatError
from e2map_llm_bridge.journal import read_journal

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data")
MAP = os.path.join(DATA, "journal_map")
FILES = sorted(os.listdir(MAP))


def test_the_journal_is_replayed_as_e2map_core_does():
    m = load_e2map(MAP)
    assert (m.generation, m.events, m.journal_records, m.journal_warning) == (1, 5, 4, "")
    np.testing.assert_array_equal(m.emotion, np.load(os.path.join(DATA, "journal_map_expected_emotion.npy")))


def _states():
    """Emotion after 1 (the snapshot), 2, ... 5 events."""
    snapshot = np.load(os.path.join(MAP, "emotion.npy"))
    cells = np.load(os.path.join(MAP, "emotion_cells.npy"))
    records, _, _ = read_journal(os.path.join(MAP, "journal.g1.log"), 2)
    states = {1: snapshot.copy()}
    e = snapshot.copy()
    for r in records:
        e[np.searchsorted(cells, r["cells"])] = r["after"]
        states[r["seq"]] = e.copy()
    return states


def _variants(data, rng):
    yield b"", "empty"
    for cut in sorted({1, len(data) // 4, len(data) // 2, len(data) - 9, len(data) - 1}):
        if 0 < cut < len(data):
            yield data[:cut], "cut to %d bytes" % cut
    for k in range(22):
        p = 0 if k == 0 else len(data) - 1 if k == 1 else rng.randrange(len(data))
        d = bytearray(data)
        d[p] ^= 1 << rng.randrange(8)
        yield bytes(d), "byte %d flipped" % p


def test_damaged_files_are_refused_naming_the_file_or_load_an_earlier_state(tmp_path):
    rng = random.Random(11)
    states = _states()
    variants = refused = 0
    for name in FILES:
        with open(os.path.join(MAP, name), "rb") as f:
            data = f.read()
        for damaged, what in _variants(data, rng):
            work = str(tmp_path / ("v%d" % variants))
            shutil.copytree(MAP, work)
            with open(os.path.join(work, name), "wb") as f:
                f.write(damaged)
            variants += 1
            try:
                m = load_e2map(work)
            except MapFormatError as e:
                refused += 1
                assert name in str(e), "%s %s: %s" % (name, what, e)
                continue
            assert m.events == 5 or name == "journal.g1.log", "%s %s loaded an earlier state" % (name, what)
            np.testing.assert_array_equal(m.emotion, states[m.events])
            assert m.events == 5 or m.journal_warning or damaged.endswith(b"\n") or not damaged
            shutil.rmtree(work)
    assert variants >= 200
    print("python corpus: %d variants, %d refused naming the file" % (variants, refused))


@pytest.mark.parametrize("seq", [1, 3])
def test_a_journal_out_of_sequence_is_refused(seq):
    with pytest.raises(MapFormatError, match="duplicated or lost"):
        read_journal(os.path.join(MAP, "journal.g1.log"), seq)
