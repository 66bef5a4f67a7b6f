"""Pixel encoders of the map builder: labels (segmentation -> text embeddings) and onnx
(a user-supplied dense image encoder and its text encoder, here tiny generated models)."""

import os

import numpy as np
import pytest
import yaml
from onnx_models import write_colour_encoder

from e2map_llm_bridge.encoders import HashingEncoder, make_encoder
from e2map_llm_bridge.errors import EncoderError
from e2map_llm_bridge.map_builder import Frame
from e2map_llm_bridge.pixel_encoders import LabelPixelEncoder, make_pixel_encoder


def _frame(seg=None, labels=None, rgb=None, shape=(4, 6)):
    return Frame(
        stamp=0.0,
        depth=np.ones(shape, np.float32),
        K=(5.0, 5.0, 3.0, 2.0),
        pose=np.eye(4),
        rgb=rgb,
        segmentation=seg,
        segmentation_labels=labels or {},
    )


def test_labels_encoder_maps_instances_to_one_row_per_label():
    enc = LabelPixelEncoder(text=HashingEncoder(16), ignore_labels=("sky",))
    seg = np.array([[0, 1, 2, 3], [4, 9, 1, 2]], dtype=np.uint16)
    out = enc.encode(_frame(seg, {1: "chair", 2: "table", 3: "chair", 4: "sky"}, shape=seg.shape))
    assert enc.label_names == ["chair", "table"]
    # id 0 (nothing), the ignored label and an id missing from the table get row 0 (no feature)
    np.testing.assert_array_equal(out["ids"], [[0, 1, 2, 1], [0, 0, 1, 2]])
    assert out["table"].shape == (3, 16)
    np.testing.assert_allclose(out["table"][0], 0.0)
    np.testing.assert_allclose(out["table"][1], HashingEncoder(16).encode(["chair"])[0], atol=1e-6)
    # a later frame with a new label appends a row and keeps the old ones
    out2 = enc.encode(_frame(np.array([[5]], np.uint16), {5: "sofa"}, shape=(1, 1)))
    assert enc.label_names == ["chair", "table", "sofa"] and out2["ids"][0, 0] == 3


def test_labels_encoder_needs_a_uint16_segmentation():
    enc = LabelPixelEncoder(text=HashingEncoder(16))
    with pytest.raises(EncoderError, match="segmentation"):
        enc.encode(_frame())
    with pytest.raises(EncoderError, match="uint16"):
        enc.encode(_frame(np.zeros((4, 6), np.int32)))


def test_unknown_pixel_encoder_is_a_clear_error():
    with pytest.raises(EncoderError, match="unknown pixel encoder 'clip'"):
        make_pixel_encoder("clip")


@pytest.fixture(scope="module")
def colour_dir(tmp_path_factory):
    return write_colour_encoder(str(tmp_path_factory.mktemp("colour")))


def test_onnx_encoder_gives_normalised_dense_features_in_the_text_space(colour_dir):
    enc = make_pixel_encoder("onnx", model_dir=colour_dir)
    assert enc.dim == 8 and enc.text_encoder.startswith("onnx:")
    rgb = np.zeros((24, 32, 3), np.uint8)
    rgb[:, :16] = (255, 0, 0)
    rgb[:, 16:] = (0, 0, 255)
    feats = enc.encode(_frame(rgb=rgb, shape=(24, 32)))["features"]
    assert feats.shape == (12, 16, 8)  # the model's stride-2 output, sampled by the core
    np.testing.assert_allclose(np.linalg.norm(feats, axis=2), 1.0, atol=1e-5)
    text = make_encoder(enc.text_encoder)  # the name e2map.yaml records, as grounding loads it
    red, blue = text.encode(["red", "blue"])
    assert feats[6, 2] @ red > 0.9 and feats[6, 2] @ blue < 0.2
    assert feats[6, 12] @ blue > 0.9


def test_onnx_encoder_rejects_inconsistent_or_missing_models(tmp_path, colour_dir):
    bad = write_colour_encoder(str(tmp_path / "bad"), image_out_dim=5)
    enc = make_pixel_encoder("onnx", model_dir=bad)
    with pytest.raises(EncoderError, match=r"\[1, 8, h, w\]"):
        enc.encode(_frame(rgb=np.zeros((24, 32, 3), np.uint8), shape=(24, 32)))
    with pytest.raises(EncoderError, match="needs an RGB image"):
        make_pixel_encoder("onnx", model_dir=colour_dir).encode(_frame())
    with pytest.raises(EncoderError, match="no encoder.yaml"):
        make_pixel_encoder("onnx", model_dir=str(tmp_path))
    spec_path = os.path.join(bad, "encoder.yaml")
    with open(spec_path) as fh:
        spec = yaml.safe_load(fh)
    spec["image_model"] = "missing.onnx"
    with open(spec_path, "w") as fh:
        yaml.safe_dump(spec, fh)
    with pytest.raises(EncoderError, match="ONNX model not found"):
        make_pixel_encoder("onnx", model_dir=bad)
