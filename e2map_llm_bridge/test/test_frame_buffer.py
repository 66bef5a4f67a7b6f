"""Unit tests of the reflection node's frame ring buffer (no ROS master needed)."""

import threading
import time

import pytest

from e2map_llm_bridge.frame_buffer import FrameBuffer


def test_keeps_only_duration_and_max_frames():
    buf = FrameBuffer(duration=1.0, max_frames=100)
    for k in range(31):  # 0.0 .. 3.0 s at 10 Hz
        buf.push(k * 0.1, "f%d" % k)
    # newest 3.0 s: frames >= 2.0 s stay (11 frames)
    assert len(buf) == 11
    assert buf.span() == pytest.approx((2.0, 3.0))
    small = FrameBuffer(duration=100.0, max_frames=4)
    for k in range(10):
        small.push(float(k), k)
    assert len(small) == 4
    assert small.span() == (6.0, 9.0)


def test_nearest_and_out_of_order_and_replace():
    buf = FrameBuffer(duration=10.0, max_frames=10)
    assert buf.nearest(1.0) is None
    buf.push(2.0, "b")
    buf.push(1.0, "a")  # out of order: inserted before
    buf.push(3.0, "c")
    buf.push(2.0, "B")  # same stamp: replaced
    assert len(buf) == 3
    assert buf.nearest(2.2) == (2.0, "B")
    assert buf.nearest(1.5) == (1.0, "a")  # tie: earlier frame wins
    assert buf.nearest(-5.0) == (1.0, "a")
    assert buf.nearest(99.0) == (3.0, "c")


def test_rejects_bad_values():
    with pytest.raises(ValueError):
        FrameBuffer(duration=0.0)
    with pytest.raises(ValueError):
        FrameBuffer(max_frames=0)
    buf = FrameBuffer()
    with pytest.raises(ValueError):
        buf.push(float("nan"), "x")
    with pytest.raises(ValueError):
        buf.triplet(1.0, -0.5, 0.0)


def test_triplet_complete_when_frames_cover_the_window():
    buf = FrameBuffer(duration=10.0, max_frames=100)
    for k in range(50):  # 0.0 .. 4.9 s at 10 Hz
        buf.push(k * 0.1, k)
    got = buf.triplet(2.0, 1.0, timeout=0.0)
    assert got["complete"] is True
    assert got["note"] == ""
    assert got["frames"] == [10, 20, 30]
    assert got["stamps"] == pytest.approx([1.0, 2.0, 3.0])


def test_triplet_waits_for_t_plus_h_frame():
    buf = FrameBuffer(duration=10.0, max_frames=100)
    for k in range(21):  # up to 2.0 s
        buf.push(k * 0.1, k)

    def late_frames():
        time.sleep(0.15)
        for k in range(21, 31):
            buf.push(k * 0.1, k)

    th = threading.Thread(target=late_frames)
    th.start()
    got = buf.triplet(2.0, 1.0, timeout=5.0)
    th.join()
    assert got["complete"] is True
    assert got["frames"][2] == 30


def test_triplet_times_out_and_uses_nearest_frames():
    buf = FrameBuffer(duration=10.0, max_frames=100)
    for k in range(15, 22):  # 1.5 .. 2.1 s only
        buf.push(k * 0.1, k)
    t0 = time.monotonic()
    got = buf.triplet(2.0, 1.0, timeout=0.2)
    assert time.monotonic() - t0 >= 0.2
    assert got["complete"] is False
    assert "t+h" in got["note"] and "t-h" in got["note"]
    assert got["frames"] == [15, 20, 21]


def test_triplet_on_empty_buffer():
    got = FrameBuffer().triplet(2.0, 1.0, timeout=0.0)
    assert got == {"frames": [], "stamps": [], "complete": False, "note": "no camera frame received"}
