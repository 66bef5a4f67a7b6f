"""Grounding object words on per-cell features: small synthetic maps and the sample room."""

import os

import numpy as np
import pytest

from e2map_llm_bridge.config import GroundingSettings
from e2map_llm_bridge.encoders import HashingEncoder
from e2map_llm_bridge.errors import GroundingError
from e2map_llm_bridge.grounding import Grounder
from libtest_helpers import feature_map

ENC = HashingEncoder(64)
NEUTRAL = ["other", "floor", "ball"]


def two_boxes():
    # a clean 4x4 "box" at cells x 2..5, y 2..5 and a blurred 6x3 "box" at x 12..17, y 10..12
    return feature_map(
        ENC, 20, [("box", 2, 2, 5, 5), ("box", 12, 10, 17, 12), ("ball", 10, 2, 11, 3)], blend={1: ("ball", 0.9)}
    )


def test_confidence_picks_the_most_similar_cluster():
    g = Grounder(two_boxes(), ENC, GroundingSettings(neutral_words=NEUTRAL))
    c = g.ground("box")
    assert c.size == 16
    assert c.centroid == pytest.approx((0.2, 0.2))
    assert c.mean_similarity == pytest.approx(1.0, abs=2e-3)
    assert (c.clusters_found, c.clusters_kept) == (2, 2)
    assert sorted(c.cells.tolist())[:4] == [42, 43, 44, 45]


def test_largest_and_nearest_choices():
    m = two_boxes()
    c = Grounder(m, ENC, GroundingSettings(neutral_words=NEUTRAL, choose="largest")).ground("box")
    assert c.size == 18 and c.centroid == pytest.approx((0.75, 0.575))
    near = Grounder(m, ENC, GroundingSettings(neutral_words=NEUTRAL, choose="nearest"))
    assert near.ground("box", near_xy=(0.9, 0.6)).size == 18
    assert near.ground("box", near_xy=(0.0, 0.0)).size == 16
    assert near.ground("box").size == 16  # no reference point: falls back to confidence


def test_small_and_dissimilar_clusters_are_rejected():
    m = two_boxes()
    g = Grounder(m, ENC, GroundingSettings(neutral_words=NEUTRAL, min_cluster_cells=17, choose="confidence"))
    assert g.ground("box").size == 18
    g = Grounder(m, ENC, GroundingSettings(neutral_words=NEUTRAL, min_mean_similarity=0.999))
    assert g.ground("box").size == 16
    g = Grounder(m, ENC, GroundingSettings(neutral_words=NEUTRAL, min_cluster_cells=20))
    with pytest.raises(GroundingError) as e:
        g.ground("box")
    assert "2 cluster(s) found but all rejected (best: 16 cells" in e.value.message


def test_unknown_word_is_an_error():
    with pytest.raises(GroundingError) as e:
        Grounder(two_boxes(), ENC, GroundingSettings(neutral_words=["other", "floor", "box", "ball"])).ground("zebra")
    assert "not found on the map" in e.value.message


def test_map_without_features_or_wrong_dimension():
    m = two_boxes()
    with pytest.raises(GroundingError) as e:
        Grounder(m, HashingEncoder(32))
    assert "32-d vectors but the map's features are 64-d" in e.value.message
    m.features = None
    with pytest.raises(GroundingError):
        Grounder(m, ENC)


# word as a user says it -> the label of the sample room it must find (words of labels the
# room does not have are skipped, so the test follows config/maps/room/objects.yaml)
ROOM_WORDS = {
    "fridge": "refrigerator",
    "refrigerator": "refrigerator",
    "couch": "sofa",
    "sofa": "sofa",
    "television": "tv",
    "table": "table",
    "chair": "chair",
    "picture": "picture",
    "painting": "picture",
    "microwave": "microwave",
    "bookshelf": "shelf",
    "counter": "counter",
    "plant": "plant",
}


def _room_boxes():
    import yaml

    from libtest_helpers import ROOM

    with open(os.path.join(ROOM, "objects.yaml")) as f:
        objs = yaml.safe_load(f)["objects"]
    return {o["name"]: o for o in objs if o["name"] != "wall"}


@pytest.mark.parametrize("word", sorted(ROOM_WORDS))
def test_room_with_minilm_finds_synonyms(room_map, minilm, word):
    from e2map_llm_bridge.config import load_config

    boxes = _room_boxes()
    label = ROOM_WORDS[word]
    if label not in boxes:
        pytest.skip("the sample room has no %s" % label)
    g = Grounder(room_map, minilm, load_config().grounding)
    c = g.ground(word)
    assert c.label == label
    # the cells the label image gives the object: its box minus what stands on it (the
    # microwave covers the back of the counter)
    ix, iy = np.nonzero(room_map.labels.T == room_map.label_names.index(label) + 1)
    visible = room_map.cell_center(ix, iy)
    assert c.centroid == pytest.approx((visible[0].mean(), visible[1].mean()), abs=0.03)
    assert c.centroid == pytest.approx(tuple(boxes[label]["center"]), abs=0.06)


def test_room_fridge_and_couch_cluster_sizes(room_map, minilm):
    from e2map_llm_bridge.config import load_config

    g = Grounder(room_map, minilm, load_config().grounding)
    boxes = _room_boxes()
    for word, label in (("fridge", "refrigerator"), ("couch", "sofa")):
        sx, sy = boxes[label]["size"]  # e.g. 0.7 m x 0.7 m = 14 x 14 cells
        assert g.ground(word).size == int(round(sx / 0.05)) * int(round(sy / 0.05))
