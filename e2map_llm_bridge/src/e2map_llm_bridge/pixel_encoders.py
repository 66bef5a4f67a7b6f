"""Pixel feature encoders of the map builder (plugins, chosen by name).

A pixel encoder turns one camera frame into the language features of its pixels, in the
space of a text encoder, so that grounding (grounding.py) can compare an object word with
the map's cells. Two are shipped:

* ``labels`` (the offline default): the frame's segmentation image (instance id per pixel)
  and its id -> label table; each label is embedded with the shipped text encoder
  (all-MiniLM-L6-v2), so a cell's feature is the view-weighted mean of the embeddings of the
  labels seen there, and grounding stays open-vocabulary over labels and their synonyms
  (fridge -> refrigerator). The encoding is an id image plus a table (one row per label),
  which the C++ core averages without materialising a feature image.
* ``onnx``: a user-supplied dense image encoder (LSeg-style, or CLIP with its patch tokens
  projected to the joint space) with its text encoder, run with onnxruntime. The model
  directory holds ``encoder.yaml``, the image model, the text model and a tokenizer
  (``tokenizers`` JSON); see :class:`OnnxPixelEncoder`.

``register_pixel_encoder(name, factory)`` adds more; ``make_pixel_encoder(name, **options)``
builds one. Every encoder has ``name``, ``dim`` and ``text_encoder`` (the name written to
e2map.yaml's ``encoder`` and loadable with encoders.make_encoder) and
``encode(frame) -> dict`` with either ``ids`` + ``table`` or ``features`` (the keyword
arguments of e2map_mapping.MapBuilder.integrate).
"""

import os

import numpy as np
import yaml

from .encoders import TextEncoder, make_encoder
from .errors import EncoderError

__all__ = [
    "LabelPixelEncoder",
    "OnnxPixelEncoder",
    "OnnxTextEncoder",
    "make_pixel_encoder",
    "register_pixel_encoder",
]


class LabelPixelEncoder(object):
    """Segmentation labels -> text embeddings of the labels (one table row per label).

    ``label_names`` grows as new labels are seen; row 0 of the table is "no feature" (pixels
    with id 0 or an id missing from the frame's table are not averaged)."""

    name = "labels"

    def __init__(self, text_encoder="minilm", ignore_labels=(), text=None):
        self._text = text if text is not None else make_encoder(text_encoder)
        self.text_encoder = getattr(self._text, "name", "") or _encoder_name(text_encoder)
        self.dim = int(self._text.dim)
        self.ignore_labels = set(ignore_labels)
        self.label_names = []  # row k (k >= 1) of the table is label_names[k - 1]
        self._table = np.zeros((1, self.dim), dtype=np.float32)

    def _row(self, label):
        if label in self.ignore_labels:
            return 0
        if label not in self.label_names:
            vec = np.asarray(self._text.encode([label]), dtype=np.float32).reshape(1, self.dim)
            self.label_names.append(label)
            self._table = np.vstack([self._table, vec])
        return self.label_names.index(label) + 1

    def encode(self, frame):
        """``frame.segmentation`` uint16 [h, w] and ``frame.segmentation_labels`` {id: label}
        -> {"ids": uint16 [h, w] (table rows), "table": float32 [rows, dim]}."""
        seg = frame.segmentation
        if seg is None:
            raise EncoderError("the labels encoder needs a segmentation image with the frame", code="frame")
        seg = np.asarray(seg)
        if seg.dtype != np.uint16 or seg.ndim != 2:
            raise EncoderError("segmentation must be uint16 [h, w], got %s %s" % (seg.dtype, seg.shape), code="frame")
        table = frame.segmentation_labels or {}
        top = int(seg.max()) if seg.size else 0
        lut = np.zeros(max(top, max(table.keys(), default=0)) + 1, dtype=np.uint16)
        for sid, label in table.items():
            if 0 < sid < lut.size and label:
                lut[sid] = self._row(str(label))
        return {"ids": lut[seg], "table": self._table}


def _encoder_name(name):
    return "all-MiniLM-L6-v2" if name in ("minilm", "all-MiniLM-L6-v2") else name


# ---- onnx ---------------------------------------------------------------------------------


def _session(path, threads):
    try:
        import onnxruntime as ort
    except ImportError as exc:  # pragma: no cover - onnxruntime is in tools/requirements.txt
        raise EncoderError("onnxruntime is not installed: %s" % exc)
    if not os.path.isfile(path):
        raise EncoderError("ONNX model not found: %s" % path)
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = int(threads)
    opts.inter_op_num_threads = 1
    try:
        return ort.InferenceSession(path, sess_options=opts, providers=["CPUExecutionProvider"])
    except Exception as exc:  # noqa: BLE001 - onnxruntime raises its own exception types
        raise EncoderError("cannot load ONNX model %s: %s" % (path, exc))


def load_onnx_spec(model_dir):
    """Read ``<model_dir>/encoder.yaml``: image_model, text_model, tokenizer (paths relative to
    the directory), input_size [w, h], mean, std (per RGB channel, on 0..1 pixels), name."""
    spec_path = os.path.join(model_dir, "encoder.yaml")
    if not os.path.isfile(spec_path):
        raise EncoderError("not an ONNX encoder directory (no encoder.yaml): %s" % model_dir)
    with open(spec_path) as fh:
        try:
            spec = yaml.safe_load(fh) or {}
        except yaml.YAMLError as exc:
            raise EncoderError("%s: not valid YAML: %s" % (spec_path, exc))
    for key in ("image_model", "text_model", "tokenizer", "input_size"):
        if key not in spec:
            raise EncoderError("%s: missing key %r" % (spec_path, key))
    spec = dict(spec)
    for key in ("image_model", "text_model", "tokenizer"):
        spec[key] = os.path.join(model_dir, str(spec[key]))
    size = spec["input_size"]
    if not (isinstance(size, list) and len(size) == 2 and all(isinstance(v, int) and v > 0 for v in size)):
        raise EncoderError("%s: input_size must be [width, height] in pixels" % spec_path)
    spec.setdefault("mean", [0.0, 0.0, 0.0])
    spec.setdefault("std", [1.0, 1.0, 1.0])
    spec.setdefault("name", os.path.basename(os.path.normpath(model_dir)))
    spec.setdefault("max_tokens", 32)
    return spec


class OnnxTextEncoder(TextEncoder):
    """The text half of a user-supplied ONNX encoder: token ids int64 [n, L] (and an attention
    mask, if the model takes one) -> float32 [n, dim], L2-normalised."""

    def __init__(self, model_dir, threads=1):
        spec = load_onnx_spec(model_dir)
        try:
            from tokenizers import Tokenizer
        except ImportError as exc:  # pragma: no cover
            raise EncoderError("tokenizers is not installed: %s" % exc)
        if not os.path.isfile(spec["tokenizer"]):
            raise EncoderError("tokenizer not found: %s" % spec["tokenizer"])
        self._tok = Tokenizer.from_file(spec["tokenizer"])
        self._sess = _session(spec["text_model"], threads)
        self._inputs = [i.name for i in self._sess.get_inputs()]
        self._max = int(spec["max_tokens"])
        self.name = "onnx:" + os.path.abspath(model_dir)
        self.dim = int(self.encode(["probe"]).shape[1])

    def encode(self, texts):
        texts = list(texts)
        if not texts:
            return np.zeros((0, getattr(self, "dim", 0)), dtype=np.float32)
        enc = [self._tok.encode(t).ids[: self._max] for t in texts]
        ids = np.zeros((len(enc), self._max), dtype=np.int64)
        mask = np.zeros_like(ids)
        for k, row in enumerate(enc):
            ids[k, : len(row)] = row
            mask[k, : len(row)] = 1
        feeds = {self._inputs[0]: ids}
        if len(self._inputs) > 1:
            feeds[self._inputs[1]] = mask
        out = np.asarray(self._sess.run(None, feeds)[0], dtype=np.float32)
        if out.ndim != 2 or out.shape[0] != len(texts):
            raise EncoderError("text model output must be [n, dim], got %s" % (out.shape,))
        return out / np.maximum(np.linalg.norm(out, axis=1, keepdims=True), 1e-12)


class OnnxPixelEncoder(object):
    """A dense image encoder: RGB resized to ``input_size``, normalised with mean/std, as
    float32 [1, 3, H, W] -> float32 [1, dim, h, w] per-pixel features (any h, w: the core
    samples them onto the depth pixels), L2-normalised per pixel."""

    name = "onnx"

    def __init__(self, model_dir, threads=1):
        import cv2  # noqa: F401 (Debian python3-opencv; imported here so labels does not need it)

        self.spec = load_onnx_spec(model_dir)
        self._sess = _session(self.spec["image_model"], threads)
        self._input = self._sess.get_inputs()[0].name
        self._textenc = OnnxTextEncoder(model_dir, threads)
        self.text_encoder = self._textenc.name
        self.dim = self._textenc.dim

    def encode(self, frame):
        import cv2

        rgb = frame.rgb
        if rgb is None:
            raise EncoderError("the onnx encoder needs an RGB image with the frame", code="frame")
        rgb = np.asarray(rgb)
        if rgb.dtype != np.uint8 or rgb.ndim != 3 or rgb.shape[2] != 3:
            raise EncoderError("rgb must be uint8 [h, w, 3], got %s %s" % (rgb.dtype, rgb.shape), code="frame")
        w, h = self.spec["input_size"]
        img = cv2.resize(rgb, (w, h), interpolation=cv2.INTER_AREA).astype(np.float32) / 255.0
        img = (img - np.asarray(self.spec["mean"], np.float32)) / np.asarray(self.spec["std"], np.float32)
        out = self._sess.run(None, {self._input: img.transpose(2, 0, 1)[None]})[0]
        out = np.asarray(out, dtype=np.float32)
        if out.ndim != 4 or out.shape[0] != 1 or out.shape[1] != self.dim:
            raise EncoderError(
                "image model output must be [1, %d, h, w] (the text model's dim), got %s" % (self.dim, out.shape)
            )
        feats = np.ascontiguousarray(out[0].transpose(1, 2, 0))
        feats /= np.maximum(np.linalg.norm(feats, axis=2, keepdims=True), 1e-12)
        return {"features": feats}


_PIXEL = {
    "labels": lambda **kw: LabelPixelEncoder(**kw),
    "onnx": lambda **kw: OnnxPixelEncoder(**kw),
}


def register_pixel_encoder(name, factory):
    """Register ``factory(**options) -> encoder`` under ``name`` for :func:`make_pixel_encoder`."""
    _PIXEL[name] = factory


def make_pixel_encoder(name="labels", **options):
    """A pixel encoder by name (``labels``, ``onnx`` with ``model_dir=``, or registered)."""
    if name not in _PIXEL:
        raise EncoderError("unknown pixel encoder %r (known: %s)" % (name, ", ".join(sorted(_PIXEL))))
    return _PIXEL[name](**options)
