"""Grounding object words on per-cell features: small synthetic maps and the sample room."""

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


ROOM_WORDS = {
    # word as a user says it -> (label of the object, its centre in objects.yaml)
    "fridge": (7.45, 7.35),
    "refrigerator": (7.45, 7.35),
    "couch": (1.4, 6.9),
    "sofa": (1.4, 6.9),
    "television": (3.6, 7.8),
    "table": (3.2, 4.2),
    "chair": (3.2, 3.2),
    "picture": (0.13, 3.5),
    "microwave": (6.4, 7.7),
    "cabinet": (0.5, 0.6),
    "plant": (7.5, 0.6),
}


@pytest.mark.parametrize("word", sorted(ROOM_WORDS))
def test_room_with_minilm_finds_synonyms(room_map, minilm, word):
    from e2map_llm_bridge.config import load_config

    g = Grounder(room_map, minilm, load_config().grounding)
    c = g.ground(word)
    assert c.centroid == pytest.approx(ROOM_WORDS[word], abs=0.03)


def test_room_fridge_and_couch_cluster_sizes(room_map, minilm):
    from e2map_llm_bridge.config import load_config

    g = Grounder(room_map, minilm, load_config().grounding)
    assert g.ground("fridge").size == 196  # 0.7 m x 0.7 m = 14 x 14 cells
    assert g.ground("couch").size == 576  # 1.8 m x 0.8 m = 36 x 16 cells
