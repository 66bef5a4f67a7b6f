"""The ROS-free reflection pipeline (offline backends), update requests and the journal."""

import json
import os

import numpy as np
import pytest

from e2map_llm_bridge.config import load_config
from e2map_llm_bridge.errors import BridgeError
from e2map_llm_bridge.evaluator import Emotion
from e2map_llm_bridge.images import image_data_url
from e2map_llm_bridge.reflection import (JournalWriter, ReflectionPipeline, build_update_request, read_journal,
                                         save_frames)

EVENT = {"event_type": "near_miss", "object": "person", "distance": 0.28, "robot_speed": 0.5,
         "object_speed": 1.2, "robot_pose": {"x": 5.0, "y": 3.5, "yaw": 0.0}, "stamp": 12.5}


def test_offline_pipeline_end_to_end(tmp_path):
    res = ReflectionPipeline(config=load_config()).reflect(None, EVENT)
    assert res.description.model == "offline:metadata-describer"
    assert res.emotion.model == "offline:rubric"
    assert (res.emotion.upsetness, res.emotion.guiltiness) == (2, 2)
    assert res.update_request == {"robot_pose": {"frame_id": "map", "x": 5.0, "y": 3.5, "yaw": 0.0},
                                  "score": 4.0, "object": ""}
    j = JournalWriter(str(tmp_path / "j" / "journal.jsonl"))
    j.append(res.to_record())
    j.append(res.to_record())
    recs = read_journal(j.path)
    assert len(recs) == 2
    assert recs[0]["score"] == 4.0 and recs[0]["event"]["object_position"] is None
    assert recs[0]["descriptor_model"] == "offline:metadata-describer"


def test_update_request_checks():
    e = Emotion(3, 3, "a", "b", "m")
    assert build_update_request(EVENT, e, use_object=True)["object"] == "person"
    with pytest.raises(BridgeError) as err:
        build_update_request(dict(EVENT, robot_pose={"x": float("nan"), "y": 1.0}), e)
    assert "no robot pose" in err.value.message
    with pytest.raises(BridgeError) as err:
        build_update_request(EVENT, e, score_range=(2.0, 5.0))
    assert "score 6.0 outside the accepted range [2.0, 5.0]" in err.value.message


def test_journal_writes_nan_as_null(tmp_path):
    j = JournalWriter(str(tmp_path / "journal.jsonl"))
    line = j.append({"distance": float("nan"), "a": [1.0, float("inf")]})
    assert json.loads(line) == {"a": [1.0, None], "distance": None}
    with open(j.path, "a") as f:
        f.write("{broken\n")
    assert len(read_journal(j.path)) == 1


def test_frames_saved_atomically(tmp_path):
    im = np.zeros((8, 8, 3), np.uint8)
    names = save_frames(str(tmp_path), "evt_12", [im, None, im])
    assert [os.path.basename(n) for n in names if n] == ["evt_12_0.jpg", "evt_12_2.jpg"]
    assert names[1] == ""
    assert sorted(os.listdir(str(tmp_path))) == ["evt_12_0.jpg", "evt_12_2.jpg"]


def test_image_inputs(tmp_path):
    im = np.full((1000, 500, 3), 128, np.uint8)
    url = image_data_url(im, max_side=100)
    import base64
    import cv2
    dec = cv2.imdecode(np.frombuffer(base64.b64decode(url.split(",")[1]), np.uint8), cv2.IMREAD_COLOR)
    assert dec.shape == (100, 50, 3)
    p = tmp_path / "a.png"
    cv2.imwrite(str(p), im)
    assert image_data_url(str(p)).startswith("data:image/png;base64,")
    with pytest.raises(BridgeError):
        image_data_url(np.zeros((4, 4), np.float32))
    with pytest.raises(BridgeError):
        image_data_url(b"GIF89a....")
    with pytest.raises(BridgeError):
        image_data_url(str(tmp_path / "missing.jpg"))
