"""Event descriptor (Kim et al. 2024, Sec. III-C): three frames -> first-person description.

With a multimodal backend the frames I(t-h), I(t), I(t+h) go to the model as images
(data URLs / base64), told they are a sequence, asked to describe each and then the
whole event in the first person (temperature 0.1 by default). The offline backend
("offline:metadata-describer") writes the description from the event metadata.
"""

from dataclasses import dataclass

from .backends import RoleClient
from .errors import AnswerError, BridgeError
from .events import normalise_event
from .prompts import describe_event_messages

OFFLINE_DESCRIBER_NAME = "offline:metadata-describer"

_WHAT = {
    "collision": "I collided with {obj}",
    "near_miss": "I nearly collided with {obj}",
    "human_appeared": "{Obj} suddenly appeared in my path",
    "door_opened": "{Obj} suddenly opened in front of me",
    "danger_sign": "I came close to {obj}",
    "other": "Something unexpected happened near {obj}",
}
_SUMMARY = {
    "collision": "a collision with {obj}",
    "near_miss": "a near miss with {obj}",
    "human_appeared": "{obj} appeared in my path",
    "door_opened": "{obj} opened in front of me",
    "danger_sign": "I approached {obj}",
    "other": "an unexpected event near {obj}",
}
_DEFAULT_OBJECT = {"human_appeared": "a person", "door_opened": "a door", "danger_sign": "a danger sign"}


@dataclass
class Description:
    """An event description."""

    text: str  #: first-person description
    model: str  #: backend/model, e.g. "openai:gpt-4o" or "offline:metadata-describer"


def _object_phrase(meta):
    obj = meta.get("object") or _DEFAULT_OBJECT.get(meta["event_type"], "")
    if not obj:
        return "an obstacle"
    if obj.split()[0] in ("a", "an", "the", "my"):
        return obj
    if obj in ("person", "human", "man", "woman", "child"):
        return "a " + obj
    return "the " + obj


def describe_from_metadata(metadata):
    """The offline first-person description of an event dict (deterministic)."""
    m = normalise_event(metadata)
    obj = _object_phrase(m)
    Obj = obj[0].upper() + obj[1:]
    what = _WHAT[m["event_type"]].format(obj=obj, Obj=Obj)
    parts = []
    rs = m.get("robot_speed")
    if rs is not None:
        parts.append("I was driving at %.2f m/s." % rs if rs > 0.01 else "I was standing still.")
    d = m.get("distance")
    if d is not None:
        what += " at a distance of %.2f m" % d if m["event_type"] != "collision" or d > 0.05 else ""
    parts.append(what + ".")
    os_ = m.get("object_speed")
    if os_ is not None:
        parts.append("It was moving at %.2f m/s." % os_ if os_ > 0.01 else "It was not moving.")
    pose = m.get("robot_pose")
    if pose and pose.get("x") is not None and pose.get("y") is not None:
        parts.append("This happened at (%.2f, %.2f) in the map." % (pose["x"], pose["y"]))
    summary = _SUMMARY[m["event_type"]].format(obj=obj)
    parts.append("Event: %s." % (summary[0].upper() + summary[1:]))
    return " ".join(parts)


class EventDescriptor(RoleClient):
    """``EventDescriptor(config).describe(images, metadata) -> Description``."""

    ROLE = "event_descriptor"
    OFFLINE_NAME = OFFLINE_DESCRIBER_NAME

    def describe(self, images, metadata=None, channel_order="rgb"):
        """Describe an event. ``images``: 3 frames [I(t-h), I(t), I(t+h)] (numpy uint8
        arrays in ``channel_order`` "rgb" or "bgr" (OpenCV), JPEG/PNG bytes or paths); may be
        None/empty for the offline backend."""
        if channel_order not in ("rgb", "bgr"):
            raise BridgeError("channel_order must be rgb or bgr, got %r" % channel_order, code="bad_request")
        if channel_order == "bgr" and images:
            import numpy as np

            images = [
                im[:, :, ::-1] if isinstance(im, np.ndarray) and im.ndim == 3 and im.shape[2] == 3 else im
                for im in images
            ]
        if self.backend is None:
            if not metadata:
                raise BridgeError("the offline describer needs the event metadata", code="bad_request")
            return Description(text=describe_from_metadata(metadata), model=OFFLINE_DESCRIBER_NAME)
        images = list(images or [])
        if len(images) != 3:
            raise BridgeError(
                "the event descriptor needs exactly 3 images (I(t-h), I(t), I(t+h)), got %d" % len(images),
                code="bad_request",
            )
        messages = describe_event_messages(normalise_event(metadata) if metadata else None)
        attempts = int(self.settings.answer_retries) + 1
        for _attempt in range(attempts):
            reply = self.backend.chat(messages, images=images)
            text = (reply.text or "").strip()
            if text:
                return Description(text=text[:8000], model=reply.model)
        raise AnswerError("%s gave an empty description %d time(s)" % (self.label, attempts))
