"""Images for multimodal prompts: numpy arrays, encoded bytes or files -> base64 / data URLs."""

import base64
import os

import numpy as np

from .errors import BridgeError


def _magic_mime(data):
    if data[:3] == b"\xff\xd8\xff":
        return "image/jpeg"
    if data[:8] == b"\x89PNG\r\n\x1a\n":
        return "image/png"
    return None


def encode_image(image, fmt="jpeg", max_side=640, channel_order="rgb"):
    """Encoded bytes and MIME type of an image.

    ``image``: a numpy uint8 array ``[H, W, 3]`` (``channel_order`` "rgb" or "bgr"),
    ``[H, W, 4]`` or ``[H, W]``; or JPEG/PNG bytes (passed through); or a file path.
    Arrays are downscaled so the longer side is at most ``max_side`` (0 = keep) and
    encoded as ``fmt`` ("jpeg" quality 90, or "png"). Raises BridgeError for bad input.
    """
    if isinstance(image, (bytes, bytearray)):
        mime = _magic_mime(bytes(image))
        if mime is None:
            raise BridgeError("image bytes are neither JPEG nor PNG", code="bad_image")
        return bytes(image), mime
    if isinstance(image, str):
        if not os.path.isfile(image):
            raise BridgeError("image file %s does not exist" % image, code="bad_image")
        with open(image, "rb") as f:
            data = f.read()
        mime = _magic_mime(data)
        if mime is None:
            import cv2

            arr = cv2.imread(image, cv2.IMREAD_COLOR)
            if arr is None:
                raise BridgeError("cannot read image %s" % image, code="bad_image")
            return encode_image(arr, fmt, max_side, channel_order="bgr")
        return data, mime
    import cv2

    arr = np.asarray(image)
    if (
        arr.dtype != np.uint8
        or arr.ndim not in (2, 3)
        or arr.size == 0
        or (arr.ndim == 3 and arr.shape[2] not in (1, 3, 4))
    ):
        raise BridgeError(
            "image array must be uint8 [H, W], [H, W, 3] or [H, W, 4], got %s %s" % (arr.dtype, arr.shape),
            code="bad_image",
        )
    if arr.ndim == 3 and arr.shape[2] == 1:
        arr = arr[:, :, 0]
    if arr.ndim == 3 and channel_order == "rgb":
        arr = arr[:, :, ::-1] if arr.shape[2] == 3 else arr[:, :, [2, 1, 0, 3]]  # cv2 writes BGR(A)
    if arr.ndim == 3 and arr.shape[2] == 4 and fmt == "jpeg":
        arr = arr[:, :, :3]
    h, w = arr.shape[:2]
    if max_side and max(h, w) > max_side:
        scale = float(max_side) / max(h, w)
        arr = cv2.resize(
            arr, (max(1, int(round(w * scale))), max(1, int(round(h * scale)))), interpolation=cv2.INTER_AREA
        )
    ok, buf = cv2.imencode(
        ".jpg" if fmt == "jpeg" else ".png",
        np.ascontiguousarray(arr),
        [cv2.IMWRITE_JPEG_QUALITY, 90] if fmt == "jpeg" else [],
    )
    if not ok:
        raise BridgeError("image encoding failed", code="bad_image")
    return buf.tobytes(), "image/jpeg" if fmt == "jpeg" else "image/png"


def image_base64(image, fmt="jpeg", max_side=640, channel_order="rgb"):
    """Base64 text of the encoded image (no data-URL prefix; Ollama's native API)."""
    data, _ = encode_image(image, fmt, max_side, channel_order)
    return base64.b64encode(data).decode("ascii")


def image_data_url(image, fmt="jpeg", max_side=640, channel_order="rgb"):
    """``data:image/jpeg;base64,...`` URL of the image (OpenAI image_url content)."""
    data, mime = encode_image(image, fmt, max_side, channel_order)
    return "data:%s;base64,%s" % (mime, base64.b64encode(data).decode("ascii"))
