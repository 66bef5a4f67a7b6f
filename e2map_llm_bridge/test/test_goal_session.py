"""GoalSession: the goal_selector node's request path (offline parser on the map's labels).

On the sample room's synthetic E2Map (MiniLM): a misspelt object is corrected to the map's
label, grounded there and the correction reported; an object the room lacks is refused
with the nearest labels and no goal; when the map directory gets a new generation with a
new label (as e2map_server writes after merging a novel object) the vocabulary follows.
"""

import json
import math
import shutil

import numpy as np
import pytest

from e2map_llm_bridge.config import load_config
from e2map_llm_bridge.e2map_io import OCC_OCCUPIED, load_e2map, save_e2map
from e2map_llm_bridge.goal_resolver import GoalResolver
from e2map_llm_bridge.goal_selector import GoalSelector
from e2map_llm_bridge.goal_session import GoalSession, describe_corrections, map_matcher


@pytest.fixture(scope="module")
def cfg():
    return load_config().with_overrides(backend="offline")


def _session(cfg, e2map, encoder, map_dir=None):
    def rebuild(d):
        return GoalResolver(load_e2map(d), encoder, cfg.goals, cfg.grounding)

    resolver = GoalResolver(e2map, encoder, cfg.goals, cfg.grounding)
    return GoalSession(GoalSelector(cfg), resolver, map_dir, rebuild if map_dir else None)


def test_misspelt_object_is_corrected_and_grounded(cfg, room_map, minilm):
    s = _session(cfg, room_map, minilm)
    sel = s.select("go to the refrigerater, then the sofa")
    assert sel.success, sel.message
    assert sel.code == 'go_to("refrigerator")\ngo_to("sofa")'
    assert sel.corrections == [{"word": "refrigerater", "label": "refrigerator"}]
    assert sel.message == "2 goal(s); corrected 'refrigerater' to 'refrigerator'"
    fridge = sel.goals[0]
    assert fridge.clusters[0].label == "refrigerator"
    # the same goal as the correctly spelt instruction
    ref = s.select("go to the refrigerator").goals[0]
    assert (fridge.x, fridge.y) == (ref.x, ref.y)
    rec = json.loads(json.dumps(sel.to_dict()))
    assert rec["success"] and rec["corrections"] == sel.corrections
    assert rec["goals"][0]["labels"] == ["refrigerator"]


def test_absent_object_is_refused_with_nearest_labels(cfg, room_map, minilm):
    s = _session(cfg, room_map, minilm)
    sel = s.select("go to the sofa, then the spaceship")
    assert not sel.success
    assert sel.goals == [] and sel.code == ""  # the whole plan is refused, not just the step
    assert sel.error_code == "bad_instruction"
    assert "no 'spaceship' in the map; nearest: " in sel.message
    near = sel.message.split("nearest: ", 1)[1]
    assert any(lab in near for lab in map_matcher(s.resolver).vocabulary)
    assert sel.to_dict()["goals"] == []


def test_unusable_clause_and_empty_instruction_are_refused(cfg, room_map, minilm):
    s = _session(cfg, room_map, minilm)
    for text in ("", "sing a song", "don't go near the tv"):
        sel = s.select(text)
        assert not sel.success and sel.goals == [] and sel.message, text


def test_map_without_labels_grounds_as_written(cfg, room_map, minilm):
    s = _session(cfg, room_map, minilm)
    s.resolver.grounder.labels.vocabulary = []  # as a map without a label image
    assert map_matcher(s.resolver) is None and s.vocabulary == []
    sel = s.select("go to the sofa")
    assert sel.success and sel.corrections == []


def test_describe_corrections():
    assert describe_corrections([]) == ""
    two = [{"word": "tabel", "label": "table"}, {"word": "sofaa", "label": "sofa"}]
    assert describe_corrections(two) == "corrected 'tabel' to 'table', 'sofaa' to 'sofa'"


def _add_label(map_dir, name, x0, y0, cells=6, drop_features=False):
    """A new generation of the map with ``name`` on a cells x cells block at (x0, y0) [m],
    occupied, as e2map_server saves a merged novel object: label image + label name, the
    cells' features left as observed before (the floor), or none (``drop_features``)."""
    m = load_e2map(map_dir, mmap=False)
    ix0, iy0 = m.world_to_cell(x0, y0)
    labels = np.array(m.labels, copy=True)
    names = list(m.label_names) + [name]
    labels[iy0 : iy0 + cells, ix0 : ix0 + cells] = len(names)
    m.labels, m.label_names = labels, names
    occ = np.array(m.occupancy, copy=True)
    occ[iy0 : iy0 + cells, ix0 : ix0 + cells] = OCC_OCCUPIED
    m.occupancy = occ
    m.emotion = m.emotion_cells = None  # saved as the initial emotion of every occupied cell
    if drop_features:
        keep = labels.ravel()[np.asarray(m.feature_cells)] != len(names)
        m.features, m.feature_cells = np.asarray(m.features)[keep], np.asarray(m.feature_cells)[keep]
    save_e2map(m, map_dir)


@pytest.mark.parametrize("drop_features", [False, True])
def test_vocabulary_follows_a_new_map_generation(cfg, room_map_dir, minilm, tmp_path, drop_features):
    d = str(tmp_path / "room")
    shutil.copytree(room_map_dir, d)
    s = _session(cfg, load_e2map(d), minilm, map_dir=d)
    assert s.refresh() == ""  # nothing changed
    assert "barrel" not in s.vocabulary
    before = s.select("go to the barel")
    assert not before.success and before.goals == []
    _add_label(d, "barrel", 5.0, 2.0, drop_features=drop_features)
    note = s.refresh()
    assert "reloaded" in note and "new: barrel" in note, note
    assert "barrel" in s.vocabulary
    sel = s.select("go to the barel")
    assert sel.success, sel.message
    assert sel.corrections == [{"word": "barel", "label": "barrel"}]
    g = sel.goals[0]
    assert g.clusters[0].label == "barrel"
    cx, cy = g.clusters[0].centroid
    assert abs(cx - 5.15) < 0.2 and abs(cy - 2.15) < 0.2
    assert g.clusters[0].size == 36
    assert math.hypot(g.x - cx, g.y - cy) < 1.0  # next to it, on a free cell
    assert s.refresh() == ""


def test_a_broken_new_generation_keeps_the_old_map(cfg, room_map_dir, minilm, tmp_path):
    d = str(tmp_path / "room")
    shutil.copytree(room_map_dir, d)
    s = _session(cfg, load_e2map(d), minilm, map_dir=d)
    with open(str(tmp_path / "room" / "e2map.yaml"), "w") as f:
        f.write("not: [a map\n")
    note = s.refresh()
    assert "cannot be loaded, keeping the previous one" in note
    assert s.select("go to the sofa").success
