#!/usr/bin/env python3
"""Builds the sample room's synthetic E2Map (language features) for the system rostest and
prints its directory (used as `<param command=...>` so the map exists before the nodes start).

Encoder: the hashing test encoder of e2map_llm_bridge (fast, numpy only, exact object words),
noise 0.1, seed 7. Arguments: the output directory (rebuilt every run) and, optionally, a
reflection journal to start afresh: the file and the event frames beside it are removed.
"""

import glob
import os
import sys

from e2map_llm_bridge.encoders import HashingEncoder
from e2map_llm_bridge.synth_map import write_synthetic_map


def main():
    if len(sys.argv) not in (2, 3):
        sys.stderr.write("usage: make_room_e2map.py OUT_DIR [JOURNAL]\n")
        return 2
    if len(sys.argv) == 3:
        journal = os.path.abspath(sys.argv[2])
        for stale in [journal] + glob.glob(os.path.join(os.path.dirname(journal), "evt_*.png")):
            if os.path.isfile(stale):
                os.remove(stale)
    here = os.path.dirname(os.path.realpath(__file__))
    scene = os.path.normpath(os.path.join(here, "..", "..", "config", "maps", "room"))
    out = sys.argv[1]
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    write_synthetic_map(scene, out, HashingEncoder(64), noise=0.1, seed=7)
    sys.stdout.write(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
