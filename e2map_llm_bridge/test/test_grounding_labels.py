"""Grounding on a labelled map: the calibrated threshold, refusals naming the nearest labels,
and --map sources (E2Map directory, e2map.yaml, map_server YAML with objects.yaml)."""

import os

import pytest

from e2map_llm_bridge.config import GroundingSettings
from e2map_llm_bridge.defaults import GROUNDING_MIN_SIMILARITY
from e2map_llm_bridge.e2map_io import save_e2map
from e2map_llm_bridge.errors import GroundingError, MapFormatError
from e2map_llm_bridge.grounding import Grounder, LabelVocabulary
from e2map_llm_bridge.grounding_calibration import calibrate, roc_auc, youden_threshold
from e2map_llm_bridge.map_source import load_map, map_kind
from e2map_llm_bridge.synth_map import build_synthetic_map
from libtest_helpers import LABEL_ROOM, ROOM, write_label_scene

CENTRES = {b[0]: (b[1], b[2]) for b in LABEL_ROOM}
MUST_GROUND = {"fridge": "refrigerator", "couch": "sofa", "television": "tv", "bookshelf": "shelf",
               "painting": "picture"}  # fmt: skip
MUST_REFUSE = ["lamp", "bed", "window", "oven", "piano"]


@pytest.fixture(scope="module")
def scene_dir(tmp_path_factory):
    d = str(tmp_path_factory.mktemp("label_room"))
    write_label_scene(d)
    return d


@pytest.fixture(scope="module")
def label_room(scene_dir, minilm):
    return build_synthetic_map(scene_dir, minilm)


def test_calibration_on_the_shipped_pairs_gives_the_default_threshold(minilm):
    fig = calibrate(minilm)
    assert fig["threshold"] == pytest.approx(GROUNDING_MIN_SIMILARITY, abs=5e-4)
    assert fig["auc"] >= 0.95
    assert fig["tpr"] >= 0.85 and fig["fpr"] <= 0.05
    assert fig["positives"] >= 60 and fig["negatives"] >= 1000


def test_auc_and_youden_on_known_scores():
    assert roc_auc([0.9, 0.8], [0.1, 0.2]) == 1.0
    assert roc_auc([0.5], [0.5]) == 0.5
    t, tpr, fpr = youden_threshold([0.9, 0.8, 0.3], [0.1, 0.2, 0.85])
    # best cut: all positives in, one negative (0.85) through; midway between 0.2 and 0.3
    assert t == pytest.approx(0.25) and (tpr, fpr) == (1.0, pytest.approx(1 / 3))


@pytest.mark.parametrize("word", sorted(MUST_GROUND))
def test_synonyms_ground_to_their_label_under_the_default_threshold(label_room, minilm, word):
    c = Grounder(label_room, minilm, GroundingSettings()).ground(word)
    assert c.label == MUST_GROUND[word]
    assert c.similarity >= GROUNDING_MIN_SIMILARITY
    assert c.centroid == pytest.approx(CENTRES[MUST_GROUND[word]], abs=0.06)
    d = c.to_dict()
    assert d["label"] == MUST_GROUND[word] and d["similarity"] == pytest.approx(c.similarity, abs=1e-4)


@pytest.mark.parametrize("word", MUST_REFUSE)
def test_objects_not_in_the_room_are_refused_with_the_nearest_labels(label_room, minilm, word):
    with pytest.raises(GroundingError) as e:
        Grounder(label_room, minilm, GroundingSettings()).ground(word)
    msg = e.value.message
    assert msg.startswith("no %r in the map; nearest: " % word)
    nearest = msg.split("nearest: ")[1].split(" (")[0].split(", ")
    assert len(nearest) == 3 and all(len(n.split()) == 2 for n in nearest)


def test_relaxing_the_threshold_lets_a_near_word_through(label_room, minilm):
    c = Grounder(label_room, minilm, GroundingSettings(min_similarity=0.3)).ground("window")
    assert c.label == "door" and c.similarity < GROUNDING_MIN_SIMILARITY


def test_label_vocabulary_matches_like_the_grounder(minilm):
    v = LabelVocabulary(minilm, [b[0] for b in LABEL_ROOM])
    assert v.match("fridge")[0] == "refrigerator"
    with pytest.raises(GroundingError):
        v.match("piano")
    assert [lab for lab, _ in v.nearest_labels("couch")][0] == "sofa"


def test_map_source_kinds(scene_dir, label_room, tmp_path):
    yaml_path = os.path.join(scene_dir, "room.yaml")
    assert map_kind(yaml_path) == ("scene", scene_dir)
    assert map_kind(scene_dir) == ("scene", scene_dir)
    e2 = str(tmp_path / "e2map")
    save_e2map(label_room, e2)
    assert map_kind(e2) == ("e2map", e2)
    assert map_kind(os.path.join(e2, "e2map.yaml")) == ("e2map", e2)
    for bad, why in ((str(tmp_path / "missing"), "no such map"), (str(tmp_path), "not an E2Map directory")):
        with pytest.raises(MapFormatError) as e:
            map_kind(bad)
        assert why in e.value.message
    lone = tmp_path / "lone"
    lone.mkdir()
    (lone / "m.yaml").write_text("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")
    with pytest.raises(MapFormatError) as e:
        map_kind(str(lone / "m.yaml"))
    assert "without an objects.yaml" in e.value.message


def test_saved_e2map_and_scene_ground_alike(scene_dir, label_room, minilm, tmp_path):
    e2 = str(tmp_path / "e2map")
    save_e2map(label_room, e2)
    for source in (e2, os.path.join(scene_dir, "room.yaml")):
        m, enc = load_map(source, lambda hint: minilm)
        c = Grounder(m, enc, GroundingSettings()).ground("fridge")
        assert c.label == "refrigerator" and c.size == 196


def test_the_sample_room_yaml_is_a_map_source(minilm):
    m, _ = load_map(os.path.join(ROOM, "room.yaml"), lambda hint: minilm)
    c = Grounder(m, minilm, GroundingSettings()).ground("chair")
    assert c.label == "chair"
    with pytest.raises(GroundingError) as e:
        Grounder(m, minilm, GroundingSettings()).ground("piano")
    assert e.value.message.startswith("no 'piano' in the map; nearest: ")
