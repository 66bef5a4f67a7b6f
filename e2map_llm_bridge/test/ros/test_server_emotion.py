"""The score range from e2map_server's emotion/* parameters (rospy's parameter calls faked)."""

import pytest

pytest.importorskip("rospy")

from e2map_llm_bridge_ros import server_emotion

from e2map_llm_bridge.defaults import SCORE_RANGE


class FakeParams(object):
    def __init__(self, params):
        self.params = params

    def get_param(self, name, *default):
        node = self.params
        for part in name.strip("/").split("/"):
            if not isinstance(node, dict) or part not in node:
                if default:
                    return default[0]
                raise KeyError(name)
            node = node[part]
        return node


@pytest.fixture
def fake(monkeypatch):
    def install(params):
        f = FakeParams(params)
        monkeypatch.setattr(server_emotion.rospy, "get_param", f.get_param)
        monkeypatch.setattr(server_emotion.rospy, "is_shutdown", lambda: False)

    return install


def test_uses_the_servers_range_once_ready(fake):
    fake({"e2map_server": {"emotion": {"ready": True, "score_min": 1, "score_max": 5.0, "sigma0": 0.1}}})
    assert server_emotion.server_score_range("/e2map_server", 0.0) == ((1.0, 5.0), "")


def test_falls_back_with_a_note_naming_the_parameter(fake):
    fake({})
    rng, note = server_emotion.server_score_range("/e2map_server", 0.1)
    assert rng == SCORE_RANGE and "/e2map_server/emotion/ready not set after 0.1 s" in note
    fake({"srv": {"emotion": {"ready": True, "score_min": 2.0}}})
    rng, note = server_emotion.server_score_range("/srv", 0.0)
    assert rng == SCORE_RANGE and "/srv/emotion/score_max is not set" in note
    fake({"srv": {"emotion": {"ready": True, "score_min": 7.0, "score_max": 6.0}}})
    rng, note = server_emotion.server_score_range("/srv", 0.0)
    assert rng == SCORE_RANGE and "score_min 7 > score_max 6" in note
