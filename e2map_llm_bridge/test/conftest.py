"""Shared fixtures of the ROS-free library tests (no ROS master needed)."""

import os
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.join(HERE, "..", "src")
if SRC not in sys.path:
    sys.path.insert(0, os.path.normpath(SRC))


@pytest.fixture(scope="session")
def minilm():
    """The real all-MiniLM-L6-v2 encoder, loaded once per session."""
    from e2map_llm_bridge.encoders import MiniLMEncoder

    return MiniLMEncoder()


@pytest.fixture(scope="session")
def room_map_dir(tmp_path_factory, minilm):
    """The synthetic E2Map of the sample room (MiniLM features), written once."""
    from e2map_llm_bridge.synth_map import write_synthetic_map
    from libtest_helpers import ROOM

    out = str(tmp_path_factory.mktemp("room_e2map"))
    write_synthetic_map(ROOM, out, minilm)
    return out


@pytest.fixture(scope="session")
def room_map(room_map_dir):
    from e2map_llm_bridge.e2map_io import load_e2map

    return load_e2map(room_map_dir)
