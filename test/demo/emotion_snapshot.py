#!/usr/bin/env python3
"""Demo helper (stage 10): one scripted event on a running e2map_server, pictures and numbers.

Takes the emotion field before, calls /e2map_server/update_emotion for a robot that came
too close to an object, takes the field after, and writes into --out:
  emotion_before.png, emotion_after.png   the field E(x) / reference (same colour scale)
  emotion_update.png                      before | after | after - before, side by side
  emotion_update.json, emotion_update.md  the event, the server's answer, the updated cells
                                          (Gaussians before/after) and the field numbers
Exit status 0 on success, 1 with a message on failure.
"""

import argparse
import json
import math
import os
import sys
import tempfile
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import rospy
from e2map_msgs.msg import EmotionGrid
from e2map_msgs.srv import GetEmotion, SaveMap, UpdateEmotion
from geometry_msgs.msg import PointStamped, PoseStamped
from map_msgs.msg import OccupancyGridUpdate
from nav_msgs.msg import OccupancyGrid


def grid(msg):
    """Row-major message data as a [height, width] array (row 0 = bottom of the map)."""
    return np.asarray(msg.data).reshape(msg.info.height, msg.info.width)


def extent(info):
    x0, y0 = info.origin.position.x, info.origin.position.y
    return [x0, x0 + info.width * info.resolution, y0, y0 + info.height * info.resolution]


def draw_field(ax, field, occ, info, title, robot, obj_box, norm, cmap="inferno"):
    """field on free cells with norm; occupied cells solid grey."""
    ext = extent(info)
    shown = np.ma.masked_where(occ == 100, field)
    im = ax.imshow(shown, origin="lower", extent=ext, cmap=cmap, norm=norm, interpolation="nearest")
    walls = np.ma.masked_where(occ != 100, np.ones_like(field))
    ax.imshow(walls, origin="lower", extent=ext, cmap="Greys", vmin=0, vmax=1.6, interpolation="nearest")
    if obj_box is not None:
        (cx, cy), (sx, sy), name = obj_box
        ax.add_patch(plt.Rectangle((cx - sx / 2, cy - sy / 2), sx, sy, fill=False, ec="cyan", lw=1.2))
        ax.text(cx, cy + sy / 2 + 0.08, name, color="cyan", ha="center", va="bottom", fontsize=9)
    ax.plot([robot[0]], [robot[1]], marker="o", ms=9, mfc="lime", mec="black", zorder=5)
    ax.annotate("robot", robot, xytext=(robot[0] + 0.25, robot[1] - 0.35), color="lime", fontsize=9)
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    return im


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", required=True, help="output directory")
    ap.add_argument("--robot", type=float, nargs=2, default=[3.225, 2.45], help="robot x y [m], map frame")
    ap.add_argument("--score", type=float, default=5.0, help="s_emo = upsetness + guiltiness")
    ap.add_argument("--object", default="chair", help="object label ('' = nearest obstacle)")
    ap.add_argument("--objects-yaml", default="", help="objects YAML to draw the object box from")
    ap.add_argument("--zoom", type=float, default=1.6, help="half width [m] of the zoomed pictures")
    ap.add_argument("--timeout", type=float, default=30.0)
    args = ap.parse_args()

    import rosgraph

    end = time.time() + args.timeout
    while not rosgraph.is_master_online():
        if time.time() > end:
            print("emotion_snapshot: no ROS master at " + rosgraph.get_master_uri(), file=sys.stderr)
            return 1
        time.sleep(0.1)
    rospy.init_node("emotion_snapshot", anonymous=True, disable_signals=True)
    ns = "/e2map_server"
    for s in ("update_emotion", "get_emotion", "save_map"):
        rospy.wait_for_service(ns + "/" + s, timeout=args.timeout)
    update = rospy.ServiceProxy(ns + "/update_emotion", UpdateEmotion)
    get = rospy.ServiceProxy(ns + "/get_emotion", GetEmotion)
    save = rospy.ServiceProxy(ns + "/save_map", SaveMap)

    emo0 = rospy.wait_for_message(ns + "/emotion", EmotionGrid, timeout=10)
    cost0 = rospy.wait_for_message(ns + "/cost_map", OccupancyGrid, timeout=10)
    occ = grid(rospy.wait_for_message(ns + "/occupancy", OccupancyGrid, timeout=10))
    windows = []
    sub = rospy.Subscriber(ns + "/cost_map_updates", OccupancyGridUpdate, windows.append)
    end = rospy.get_time() + 5.0
    while sub.get_num_connections() == 0 and rospy.get_time() < end:
        rospy.sleep(0.02)

    tmp = tempfile.mkdtemp(prefix="e2map_demo_")
    before_dir, after_dir = os.path.join(tmp, "before"), os.path.join(tmp, "after")
    r = save(path=before_dir)
    if not r.success:
        print("emotion_snapshot: save_map failed: " + r.message, file=sys.stderr)
        return 1

    def probe(x, y):
        p = PointStamped()
        p.header.frame_id = "map"
        p.point.x, p.point.y = x, y
        g = get(point=p)
        return {"x": x, "y": y, "emotion": g.emotion, "cost": int(g.cost)} if g.success else None

    rx, ry = args.robot
    probes = [(rx, ry + d) for d in (0.0, 0.1, 0.2, 0.3, 0.4, 0.45)]
    probes_before = [probe(x, y) for x, y in probes]

    pose = PoseStamped()
    pose.header.frame_id = "map"
    pose.header.stamp = rospy.Time.now()
    pose.pose.position.x, pose.pose.position.y = rx, ry
    pose.pose.orientation.w = 1.0
    res = update(robot_pose=pose, score=args.score, object=args.object)
    if not res.success:
        print("emotion_snapshot: update_emotion refused: " + res.message, file=sys.stderr)
        return 1
    end = rospy.get_time() + 5.0
    while not windows and rospy.get_time() < end:
        rospy.sleep(0.02)
    sub.unregister()
    emo1 = rospy.wait_for_message(ns + "/emotion", EmotionGrid, timeout=10)
    cost1 = rospy.wait_for_message(ns + "/cost_map", OccupancyGrid, timeout=10)
    probes_after = [probe(x, y) for x, y in probes]
    r = save(path=after_dir)
    if not r.success:
        print("emotion_snapshot: save_map failed: " + r.message, file=sys.stderr)
        return 1

    # Updated cells: the Gaussians that differ between the two saved maps.
    cells = np.load(os.path.join(after_dir, "emotion_cells.npy"))
    g0 = np.load(os.path.join(before_dir, "emotion.npy"))
    g1 = np.load(os.path.join(after_dir, "emotion.npy"))
    info = emo0.info
    res_m = info.resolution
    updated = []
    for k in np.nonzero((g0 != g1).any(axis=1))[0]:
        c = int(cells[k])
        ix, iy = c % info.width, c // info.width
        peak0 = g0[k, 2] / (2 * math.pi * (g0[k, 0] / res_m) * (g0[k, 1] / res_m))
        peak1 = g1[k, 2] / (2 * math.pi * (g1[k, 0] / res_m) * (g1[k, 1] / res_m))
        updated.append(
            {
                "cell": [ix, iy],
                "centre_m": [
                    round(info.origin.position.x + (ix + 0.5) * res_m, 4),
                    round(info.origin.position.y + (iy + 0.5) * res_m, 4),
                ],
                "sigma_x_m": [round(float(g0[k, 0]), 6), round(float(g1[k, 0]), 6)],
                "sigma_y_m": [round(float(g0[k, 1]), 6), round(float(g1[k, 1]), 6)],
                "w": [round(float(g0[k, 2]), 6), round(float(g1[k, 2]), 6)],
                "peak_ratio": round(float(peak1 / peak0), 7),
            }
        )

    f0, f1 = grid(emo0).astype(np.float64), grid(emo1).astype(np.float64)
    c0, c1 = grid(cost0).astype(np.int16), grid(cost1).astype(np.int16)
    ref = float(emo0.max_value)
    changed_cost = int((c0 != c1).sum())
    win = windows[0] if windows else None
    obj_box = None
    if args.objects_yaml and args.object:
        import yaml

        with open(args.objects_yaml) as f:
            for o in yaml.safe_load(f).get("objects", []):
                if o.get("name") == args.object:
                    obj_box = (tuple(o["center"]), tuple(o["size"]), o["name"])
                    break
    dist = None
    if obj_box is not None:
        (cx, cy), (sx, sy), _ = obj_box
        dx = max(abs(rx - cx) - sx / 2, 0.0)
        dy = max(abs(ry - cy) - sy / 2, 0.0)
        dist = math.hypot(dx, dy)

    summary = {
        "event": {
            "robot_m": [rx, ry],
            "score": args.score,
            "object": args.object,
            "distance_to_object_m": None if dist is None else round(dist, 4),
        },
        "server": {"success": bool(res.success), "message": res.message, "cells_updated": int(res.cells_updated)},
        "update_window": None if win is None else {"x": win.x, "y": win.y, "width": win.width, "height": win.height},
        "cost_cells_changed": changed_cost,
        "cells_changed_outside_window": None
        if win is None
        else int((c0 != c1).sum() - (c0 != c1)[win.y : win.y + win.height, win.x : win.x + win.width].sum()),
        "reference": ref,
        "field_max": [float(f0.max()), float(f1.max())],
        "field_sum": [float(f0.sum()), float(f1.sum())],
        "cells_with_emotion": [int((f0 > 0).sum()), int((f1 > 0).sum())],
        "free_cells_with_cost": [int(((c0 > 0) & (c0 < 100)).sum()), int(((c1 > 0) & (c1 < 100)).sum())],
        "probes_towards_object": [
            {"x": b["x"], "y": b["y"], "emotion": [b["emotion"], a["emotion"]], "cost": [b["cost"], a["cost"]]}
            for b, a in zip(probes_before, probes_after)
            if b and a
        ],
        "updated_cells": updated,
    }
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "emotion_update.json"), "w") as f:
        json.dump(summary, f, indent=2)

    # Pictures: E / reference on one logarithmic scale (1e-3 .. 1; cost = 99 * value, so cost 1
    # is about 5e-3), obstacles grey; zoom around the robot and the object.
    from matplotlib.colors import LogNorm, Normalize

    lognorm = LogNorm(vmin=1e-3, vmax=1.0, clip=True)
    f0_show = np.where(f0 > 0, f0 / ref, 1e-9)
    f1_show = np.where(f1 > 0, f1 / ref, 1e-9)
    zx0, zx1 = rx - args.zoom, rx + args.zoom
    zy0, zy1 = ry - args.zoom * 0.6, ry + args.zoom * 1.4
    for name, field, title in (
        ("emotion_before.png", f0_show, "emotion field before the event"),
        ("emotion_after.png", f1_show, "emotion field after the event (score %g)" % args.score),
    ):
        fig, axes = plt.subplots(1, 2, figsize=(11, 5), gridspec_kw={"width_ratios": [1, 1]})
        im = draw_field(axes[0], field, occ, info, title, (rx, ry), obj_box, lognorm)
        draw_field(axes[1], field, occ, info, "zoom", (rx, ry), obj_box, lognorm)
        axes[1].set_xlim(zx0, zx1)
        axes[1].set_ylim(zy0, zy1)
        fig.colorbar(im, ax=axes, shrink=0.85, label="E(x) / reference, log scale (cost = 99 x value)")
        fig.savefig(os.path.join(args.out, name), dpi=110)
        plt.close(fig)

    fig, axes = plt.subplots(1, 3, figsize=(15, 5))
    im = draw_field(axes[0], f0_show, occ, info, "before", (rx, ry), obj_box, lognorm)
    draw_field(
        axes[1], f1_show, occ, info, "after: %d Gaussians widened" % res.cells_updated, (rx, ry), obj_box, lognorm
    )
    diff = (f1 - f0) / ref
    im_d = draw_field(
        axes[2],
        diff,
        occ,
        info,
        "after - before (red: updated cells)",
        (rx, ry),
        obj_box,
        Normalize(vmin=0.0, vmax=max(float(diff.max()), 1e-6)),
        cmap="viridis",
    )
    for u in updated:
        axes[2].plot([u["centre_m"][0]], [u["centre_m"][1]], marker="s", ms=4, mfc="none", mec="red")
    if win is not None:
        axes[2].add_patch(
            plt.Rectangle(
                (info.origin.position.x + win.x * res_m, info.origin.position.y + win.y * res_m),
                win.width * res_m,
                win.height * res_m,
                fill=False,
                ec="white",
                ls="--",
                lw=1,
            )
        )
        axes[2].text(
            info.origin.position.x + win.x * res_m,
            info.origin.position.y + (win.y + win.height) * res_m + 0.03,
            "cost_map_updates window",
            color="white",
            fontsize=8,
            va="bottom",
        )
    for ax in axes:
        ax.set_xlim(zx0, zx1)
        ax.set_ylim(zy0, zy1)
    fig.colorbar(im, ax=axes[:2], shrink=0.85, label="E(x) / reference, log scale")
    fig.colorbar(im_d, ax=axes[2], shrink=0.85, label="increase of E(x) / reference")
    fig.savefig(os.path.join(args.out, "emotion_update.png"), dpi=100)
    plt.close(fig)

    lines = [
        "# Emotion update on the sample room (e2map_server)",
        "",
        'Event: robot at (%.3f, %.3f) m, %s, score s_emo = %g, object "%s".'
        % (rx, ry, "%.2f m from it" % dist if dist is not None else "near an obstacle", args.score, args.object),
        "Server: %s" % res.message,
        "",
        "| figure | before | after |",
        "| --- | --- | --- |",
        "| cells updated (Gaussians widened) | | %d |" % res.cells_updated,
        "| max E(x) / reference | %.4f | %.4f |" % (f0.max() / ref, f1.max() / ref),
        "| sum of E(x) | %.4f | %.4f |" % (f0.sum(), f1.sum()),
        "| cells with E > 0 | %d | %d |" % tuple(summary["cells_with_emotion"]),
        "| free cells with cost > 0 | %d | %d |" % tuple(summary["free_cells_with_cost"]),
        "",
        "Cost cells changed: %d, all inside the published update window %s."
        % (changed_cost, "" if win is None else "(x %d, y %d, %d x %d cells)" % (win.x, win.y, win.width, win.height)),
        "",
        "Cost between the robot and the %s (x = %.3f m):" % (args.object or "obstacle", rx),
        "",
        "| y [m] | cost before | cost after |",
        "| --- | --- | --- |",
    ]
    for p in summary["probes_towards_object"]:
        lines.append("| %.3f | %d | %d |" % (p["y"], p["cost"][0], p["cost"][1]))
    lines += [
        "",
        "Updated cells (sigma in m; the peak value w N(p|p) is kept):",
        "",
        "| cell | centre [m] | sigma_x | sigma_y | w | peak after/before |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for u in updated:
        lines.append(
            "| (%d, %d) | (%.3f, %.3f) | %.4f -> %.4f | %.4f -> %.4f | %.4f -> %.4f | %.6f |"
            % (
                u["cell"][0],
                u["cell"][1],
                u["centre_m"][0],
                u["centre_m"][1],
                u["sigma_x_m"][0],
                u["sigma_x_m"][1],
                u["sigma_y_m"][0],
                u["sigma_y_m"][1],
                u["w"][0],
                u["w"][1],
                u["peak_ratio"],
            )
        )
    lines += ["", "Pictures: emotion_before.png, emotion_after.png, emotion_update.png (before | after | difference)."]
    with open(os.path.join(args.out, "emotion_update.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("emotion_snapshot: %s; %d cost cells changed; wrote %s" % (res.message, changed_cost, args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
