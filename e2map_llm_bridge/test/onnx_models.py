"""Tiny generated ONNX encoders for the tests of the map builder's ``onnx`` pixel encoder.

``write_colour_encoder(dir)`` writes a model directory in the format a user supplies
(encoder.yaml, image and text models, a tokenizers JSON): the image model is a 1x1
convolution from RGB to ``dim`` channels followed by 2x2 average pooling (so its output has
half the input resolution, like a real dense encoder's stride), and the text model embeds the
words red, green and blue on the same channels, so "red" matches red pixels. Real CLIP/LSeg
weights are plugged in the same way (README, "Map builder").
"""

import os

import numpy as np
import yaml

WORDS = ["[UNK]", "red", "green", "blue", "probe"]


def _image_model(dim, size, out_dim=None):
    from onnx import TensorProto, helper, numpy_helper

    out_dim = dim if out_dim is None else out_dim
    w = np.zeros((out_dim, 3, 1, 1), dtype=np.float32)
    for c in range(min(3, out_dim)):
        w[c, c, 0, 0] = 1.0
    w[3:, :, 0, 0] = 0.01  # small shared channels so no pixel is all-zero
    nodes = [
        helper.make_node("Conv", ["image", "w"], ["conv"], kernel_shape=[1, 1]),
        helper.make_node("AveragePool", ["conv"], ["features"], kernel_shape=[2, 2], strides=[2, 2]),
    ]
    graph = helper.make_graph(
        nodes,
        "colour_image_encoder",
        [helper.make_tensor_value_info("image", TensorProto.FLOAT, [1, 3, size[1], size[0]])],
        [helper.make_tensor_value_info("features", TensorProto.FLOAT, [1, out_dim, size[1] // 2, size[0] // 2])],
        [numpy_helper.from_array(w, "w")],
    )
    return helper.make_model(graph, opset_imports=[helper.make_opsetid("", 13)], ir_version=8)


def _text_model(dim):
    from onnx import TensorProto, helper, numpy_helper

    table = np.full((len(WORDS), dim), 0.01, dtype=np.float32)
    table[0] = 0.0
    for k, word in enumerate(("red", "green", "blue")):
        table[WORDS.index(word), :3] = 0.0
        table[WORDS.index(word), k] = 1.0
    nodes = [
        helper.make_node("Gather", ["table", "ids"], ["emb"], axis=0),
        helper.make_node("ReduceSum", ["emb"], ["text_features"], axes=[1], keepdims=0),
    ]
    graph = helper.make_graph(
        nodes,
        "colour_text_encoder",
        [helper.make_tensor_value_info("ids", TensorProto.INT64, ["n", "L"])],
        [helper.make_tensor_value_info("text_features", TensorProto.FLOAT, ["n", dim])],
        [numpy_helper.from_array(table, "table")],
    )
    return helper.make_model(graph, opset_imports=[helper.make_opsetid("", 12)], ir_version=8)


def _tokenizer(path):
    from tokenizers import Tokenizer, models, pre_tokenizers

    tok = Tokenizer(models.WordLevel({w: i for i, w in enumerate(WORDS)}, unk_token="[UNK]"))
    tok.pre_tokenizer = pre_tokenizers.Whitespace()
    tok.save(path)


def write_colour_encoder(directory, dim=8, size=(32, 24), image_out_dim=None):
    """Write the model directory; ``image_out_dim`` != dim makes a deliberately inconsistent one."""
    import onnx

    os.makedirs(directory, exist_ok=True)
    onnx.save(_image_model(dim, size, image_out_dim), os.path.join(directory, "image.onnx"))
    onnx.save(_text_model(dim), os.path.join(directory, "text.onnx"))
    _tokenizer(os.path.join(directory, "tokenizer.json"))
    spec = {
        "name": "test-colour",
        "image_model": "image.onnx",
        "text_model": "text.onnx",
        "tokenizer": "tokenizer.json",
        "input_size": list(size),
        "mean": [0.0, 0.0, 0.0],
        "std": [1.0, 1.0, 1.0],
        "max_tokens": 4,
    }
    with open(os.path.join(directory, "encoder.yaml"), "w") as fh:
        yaml.safe_dump(spec, fh)
    return directory
