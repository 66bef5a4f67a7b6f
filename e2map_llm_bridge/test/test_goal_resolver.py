"""Goal points of the six goal APIs on small maps (exact cell centres) and on the room."""

import math

import pytest

from e2map_llm_bridge.config import GoalSettings, GroundingSettings
from e2map_llm_bridge.encoders import HashingEncoder
from e2map_llm_bridge.errors import GoalError, GroundingError
from e2map_llm_bridge.goal_resolver import GoalResolver
from libtest_helpers import feature_map

ENC = HashingEncoder(64)
GROUND = GroundingSettings(neutral_words=["other", "floor", "ball"])


def box_map():
    # 4 m x 4 m at 0.05 m; a 9 x 9 cell box (x, y in [1.80, 2.25]) with centroid (2.025, 2.025),
    # and a 3 x 3 "ball" at cells 60..62 (x in [3.00, 3.15]), y 40..42
    return feature_map(ENC, 80, [("box", 36, 36, 44, 44), ("ball", 60, 40, 62, 42)])


def resolver(m=None, **goal_kw):
    kw = dict(margin=0.825, clearance=0.25, search_radius=1.0)
    kw.update(goal_kw)
    return GoalResolver(m or box_map(), ENC, GoalSettings(**kw), GROUND)


@pytest.mark.parametrize(
    "api,xy,yaw",
    [
        ("go_left_of", (0.975, 2.025), 0.0),  # edge 1.80 - 0.825, level with the centroid
        ("go_top_of", (2.025, 3.075), -math.pi / 2),  # edge 2.25 + 0.825
        ("go_bottom_of", (2.025, 0.975), math.pi / 2),  # edge 1.80 - 0.825
    ],
)
def test_directional_goals_are_margin_beyond_the_extreme_point(api, xy, yaw):
    g = resolver().resolve_call(api, ["box"])
    assert (g.x, g.y) == pytest.approx(xy, abs=1e-9)
    assert g.yaw == pytest.approx(yaw, abs=1e-9)
    assert g.object_centroids[0] == pytest.approx((2.025, 2.025))


def test_right_of_without_the_ball_is_symmetric():
    m = feature_map(ENC, 80, [("box", 36, 36, 44, 44), ("ball", 5, 70, 7, 72)])
    g = resolver(m).resolve_call("go_right_of", ["box"])
    assert (g.x, g.y) == pytest.approx((3.075, 2.025))  # edge 2.25 + 0.825
    assert g.yaw == pytest.approx(math.pi)


def test_right_of_blocked_point_finds_the_nearest_free_cell():
    g = resolver().resolve_call("go_right_of", ["box"])
    # cells whose centre is >= 5.5 cells from the ball's cells: ball x cells 60..62, y 40..42;
    # ideal (3.075, 2.025) = cell (61, 40): the nearest such cell is straight below/above the
    # ball at 6 cells from its row range: iy 34 or 48 (0.3 m); ties broken by lower iy.
    assert (g.x, g.y) == pytest.approx((3.075, 1.725))


def test_go_to_is_the_free_cell_nearest_the_object_from_the_previous_goal():
    r = resolver()
    # from the left: the cell 6 cells left of the box face (clearance 0.25 m = 5 cells + half a cell)
    g = r.resolve_call("go_to", ["box"], from_xy=(0.5, 2.025))
    assert (g.x, g.y) == pytest.approx((1.525, 2.025))
    assert g.yaw == pytest.approx(0.0)
    g = r.resolve_call("go_to", ["box"], from_xy=(2.025, 3.9))
    assert (g.x, g.y) == pytest.approx((2.025, 2.525))
    assert g.yaw == pytest.approx(-math.pi / 2)


def test_go_between_uses_the_midpoint_of_the_closest_pair():
    r = resolver()
    g = r.resolve_call("go_between", ["box", "ball"])
    # closest pair: box cell (44, 40) at x 2.225 and ball cell (60, 40) at x 3.025 -> midpoint 2.625, 2.025
    assert (g.x, g.y) == pytest.approx((2.625, 2.025))
    assert g.yaw == pytest.approx(math.pi / 2)
    assert [c.size for c in g.clusters] == [81, 9]


def test_go_between_blocked_midpoint_searches_nearest_free_cell():
    m = feature_map(ENC, 80, [("box", 36, 36, 44, 44), ("ball", 50, 36, 52, 44)])
    g = resolver(m).resolve_call("go_between", ["box", "ball"])
    # the gap (cells 45..49) is narrower than twice the clearance: the goal leaves it
    assert not (2.25 <= g.x <= 2.5 and 1.8 <= g.y <= 2.25)
    assert resolver(m).free_with_clearance()[m.world_to_cell(g.x, g.y)[::-1]]


def test_plan_chains_go_to_from_the_previous_goal():
    r = resolver()
    goals = r.resolve([("go_left_of", ["box"]), ("go_to", ["box"])], start_xy=(3.9, 3.9))
    assert (goals[0].x, goals[0].y) == pytest.approx((0.975, 2.025))
    assert (goals[1].x, goals[1].y) == pytest.approx((1.525, 2.025))  # nearest to the first goal


def test_no_free_cell_is_an_error():
    with pytest.raises(GoalError) as e:
        resolver(search_radius=0.3, margin=0.0, clearance=0.5).resolve_call("go_left_of", ["box"])
    assert "no free cell with 0.50 m clearance within 0.30 m" in e.value.message
    with pytest.raises(GoalError) as e:
        resolver(margin=3.0).resolve_call("go_left_of", ["box"])
    assert "off the map" in e.value.message or "no free cell" in e.value.message


def test_unknown_object_is_an_error():
    r = GoalResolver(
        box_map(),
        ENC,
        GoalSettings(),
        GroundingSettings(neutral_words=["other", "floor", "ball"], min_mean_similarity=0.5),
    )
    with pytest.raises(GroundingError) as e:
        r.resolve_call("go_to", ["zebra"])
    assert "zebra" in e.value.message


ROOM_GOALS = [
    # (call, start) -> expected goal (x, y) on the sample room's synthetic map, default parameters
    (("go_bottom_of", ["chair"]), None, (3.175, 2.125)),  # edge 2.95 - 0.8 = 2.15: tie -> lower iy
    (("go_right_of", ["chair"]), None, (4.225, 3.175)),  # edge 3.45 + 0.8 = 4.25: tie -> lower ix
    (("go_left_of", ["table"]), None, (1.775, 4.175)),
    (("go_top_of", ["table"]), None, (3.175, 5.375)),
    (("go_bottom_of", ["microwave"]), None, (6.375, 6.675)),
    (("go_to", ["fridge"]), (4.0, 4.0), None),
    (("go_between", ["table", "couch"]), None, None),
]


@pytest.mark.parametrize("call,start,expected", ROOM_GOALS, ids=[c[0][0] + ":" + "/".join(c[0][1]) for c in ROOM_GOALS])
def test_room_goals(room_map, minilm, call, start, expected):
    from e2map_llm_bridge.config import load_config

    cfg = load_config()
    r = GoalResolver(room_map, minilm, cfg.goals, cfg.grounding)
    g = r.resolve_call(call[0], call[1], from_xy=start)
    ix, iy = room_map.world_to_cell(g.x, g.y)
    assert r.free_with_clearance()[iy, ix]
    if expected is not None:
        assert (g.x, g.y) == pytest.approx(expected, abs=1e-6)
    if call[0] == "go_to":
        # next to the fridge (x 7.10..7.80, y 7.00..7.70), on its free side
        assert 6.5 < g.x < 7.1 or 6.5 < g.y < 7.0
    if call[0] == "go_between":
        # closest pair table (top edge y 4.6) / sofa (bottom edge y 6.5): midpoint y ~ 5.55
        assert 5.3 < g.y < 5.8
