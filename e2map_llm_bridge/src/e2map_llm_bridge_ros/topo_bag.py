"""LM-Nav's topological graph from a mapping bag.

    python3 -m e2map_llm_bridge_ros.topo_bag --bag mapping.bag --out DIR [--spacing 0.5] [--map E2MAP]
        [--angle 30] [--link-radius 1] [--robot-frame base_link] [--mapping-settings config/mapping.yaml]

(``python3 -m e2map_llm_bridge.cli topo-graph`` takes the same flags and runs this.)

Reads the bag as the map builder's bag tool does (map_bag.py: every /tf and /tf_static
first, then the camera topics paired by stamp with mapping.FrameAssembler), keeps keyframes
every ``spacing`` metres or ``angle_deg`` degrees (topo_graph.TopoGraphBuilder) and gives
each the mean pixel feature of the map builder's pixel encoder (the mapping settings'
``encoder``). Node poses are the robot frame's (tf map <- robot_frame at the frame's stamp),
or the camera's when robot_frame is "".
"""

import argparse
import json
import os
import sys

import numpy as np

from e2map_llm_bridge.baseline_cli import add_topo_arguments, topo_graph_settings
from e2map_llm_bridge.errors import BridgeError
from e2map_llm_bridge.map_builder import FrameError, load_mapping_settings, pixel_encoder_for
from e2map_llm_bridge.topo_graph import TopoGraphBuilder, frame_feature, planar_pose

from .map_bag import DEFAULT_TOPICS, _check_topics, _tf_buffer
from .mapping import FrameAssembler, transform_matrix


def _open_bag(path):
    import rosbag

    if not os.path.isfile(path):
        raise BridgeError("bag not found: %s" % path, code="input")
    try:
        return rosbag.Bag(path)
    except (rosbag.ROSBagException, OSError) as exc:
        raise BridgeError("cannot read bag %s: %s" % (path, exc), code="input")


def _pose(buf, rospy, frame, map_frame, robot_frame):
    """(x, y, yaw) of the node of ``frame`` (FrameError if tf has no robot pose at its stamp)."""
    if not robot_frame:
        return planar_pose(frame.pose, optical=True)
    try:
        tf = buf.lookup_transform_core(map_frame, robot_frame, rospy.Time.from_sec(frame.stamp))
    except Exception as exc:  # noqa: BLE001 - tf2 raises LookupException, ExtrapolationException, ...
        raise FrameError("no transform %s <- %s at t=%.3f: %s" % (map_frame, robot_frame, frame.stamp, exc))
    return planar_pose(transform_matrix(tf))


def build_graph_from_bag(bag_path, settings, mapping_settings="", map_frame="map", occupancy=None, topics=None):
    """The TopoGraph of a mapping bag and the count of frames skipped. ``settings``:
    TopoGraphSettings; ``mapping_settings``: the map builder's YAML ("" = its defaults) naming
    the pixel encoder; ``occupancy``: optional (grid, resolution, origin) for line-of-sight edges."""
    import rospy
    import tf2_py

    msettings = load_mapping_settings(mapping_settings)
    encoder = pixel_encoder_for(msettings)
    topics = dict(DEFAULT_TOPICS, **(topics or {}))
    need_seg, need_rgb = msettings.encoder == "labels", msettings.encoder == "onnx"
    builder = TopoGraphBuilder(settings, encoder=encoder.text_encoder)
    skipped = 0
    with _open_bag(bag_path) as bag:
        needed = ["depth", "info"] + (["segmentation", "labels"] if need_seg else []) + (["rgb"] if need_rgb else [])
        _check_topics(bag, topics, needed)
        buf = _tf_buffer(bag, rospy, tf2_py)
        asm = FrameAssembler(
            lambda target, source, stamp: buf.lookup_transform_core(target, source, stamp),
            topics,
            map_frame=map_frame,
            need_segmentation=need_seg,
            need_rgb=need_rgb,
        )
        handlers = {topics["info"]: asm.on_info, topics["labels"]: asm.on_labels, topics["depth"]: asm.on_depth}
        if need_seg:
            handlers[topics["segmentation"]] = asm.on_segmentation
        if need_rgb:
            handlers[topics["rgb"]] = asm.on_rgb
        for topic, msg, _ in bag.read_messages(topics=list(handlers)):
            try:
                frame = handlers[topic](msg)
                if frame is None:
                    continue
                pose = _pose(buf, rospy, frame, map_frame, settings.robot_frame)
                feature = frame_feature(encoder, frame) if builder.due(pose) else None
            except (FrameError, BridgeError):
                skipped += 1
                continue
            builder.add(frame.stamp, pose, feature)
    meta = {"bag": os.path.abspath(bag_path), "map_frame": map_frame, "pixel_encoder": msettings.encoder}
    return builder.graph(occupancy, meta), skipped


def occupancy_of(map_path):
    """(int8 grid, resolution, origin) of an E2Map directory or map_server YAML, for the edges."""
    from e2map_llm_bridge.e2map_io import load_e2map, load_map_server_yaml

    if os.path.isdir(map_path):
        m = load_e2map(map_path)
    else:
        m = load_map_server_yaml(map_path)
    return np.asarray(m.occupancy), float(m.resolution), (float(m.origin[0]), float(m.origin[1]))


def run(a):
    """Build and save the graph of the parsed flags; returns the summary dict."""
    settings = topo_graph_settings(a)
    occupancy = occupancy_of(a.map) if a.map else None
    graph, skipped = build_graph_from_bag(a.bag, settings, a.mapping_settings, a.map_frame, occupancy)
    graph.save(a.out)
    kinds = [e["kind"] for e in graph.edges]
    return {
        "graph": os.path.join(a.out, "graph.json"),
        "nodes": len(graph.nodes),
        "route_edges": kinds.count("route"),
        "near_edges": kinds.count("near"),
        "frames": graph.meta.get("frames", 0),
        "skipped": skipped,
        "feature_dim": int(graph.features.shape[1]),
        "encoder": graph.encoder,
    }


def main(argv=None):
    p = argparse.ArgumentParser(prog="topo_bag", description=__doc__.split("\n")[0])
    add_topo_arguments(p)
    a = p.parse_args(sys.argv[1:] if argv is None else argv)
    try:
        summary = run(a)
    except BridgeError as exc:
        sys.stderr.write("error: %s\n" % exc)
        return 1
    sys.stdout.write(json.dumps(summary) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
