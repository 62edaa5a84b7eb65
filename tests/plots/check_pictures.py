#!/usr/bin/python3
"""The pictures of a run: scripts/plot writes them, and the frames show the agents where the recording says.

Usage: check_pictures.py --sim SWIRL_SIM --root SOURCE_DIR --work DIR
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys

import matplotlib.image

FAILURES = []


def check(condition, message):
    print(("ok   " if condition else "FAIL ") + message, flush=True)
    if not condition:
        FAILURES.append(message)


def rgb(hex_colour):
    return tuple(int(hex_colour[k:k + 2], 16) / 255 for k in (1, 3, 5))


def plot(root, run):
    proc = subprocess.run(["/usr/bin/python3", os.path.join(root, "scripts", "plot"), run], capture_output=True,
                          text=True, timeout=120)
    print(proc.stdout, proc.stderr)
    check(proc.returncode == 0, f"scripts/plot {run} exited {proc.returncode}")
    return proc.stdout


def pixels_match(run, label, want_failed_black=()):
    with open(os.path.join(run, "frames.json")) as f:
        where = json.load(f)
    image = matplotlib.image.imread(os.path.join(run, "frames.png"))
    check(image.shape[1] == where["width"] and image.shape[0] == where["height"],
          f"{label}: frames.png is {image.shape[1]}x{image.shape[0]}, as laid out")
    last = max(d["frame"] for d in where["discs"])
    with open(os.path.join(run, "summary.json")) as f:
        final = {a["id"]: a["final_position"] for a in json.load(f)["agents"]}
    shown = [d for d in where["discs"] if d["in_view"]]
    check(len(shown) >= 0.75 * len(where["discs"]), f"{label}: {len(shown)} of {len(where['discs'])} discs in view")
    for d in shown:
        px = image[int(round(d["py"])), int(round(d["px"]))][:3]
        if d["id"] in want_failed_black and d["failed"]:
            check(max(px) < 0.25, f"{label}: frame {d['frame']} crosses out failed agent {d['id']} (pixel {px})")
            continue
        want = rgb(d["colour"])
        check(max(abs(a - b) for a, b in zip(px, want)) < 0.08,
              f"{label}: frame {d['frame']} ({d['view']}) shows agent {d['id']} in its colour at its position")
        if d["frame"] == last and d["view"] == "xy":
            check(abs(d["x"] - final[d["id"]][0]) < 1e-9 and abs(d["y"] - final[d["id"]][1]) < 1e-9,
                  f"{label}: the last frame puts agent {d['id']} at its final position")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--sim", required=True)
    p.add_argument("--root", required=True)
    p.add_argument("--work", required=True)
    args = p.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    scenarios = os.path.join(args.root, "scenarios", "paper")
    for name, views in (("case1-swap", 1), ("case3-swap-3d", 2), ("case5-lanes", 1)):
        run = os.path.join(args.work, name)
        subprocess.run([args.sim, os.path.join(scenarios, name + ".yaml"), "--out", run, "-q"], check=True, timeout=120)
        said = plot(args.root, run)
        for picture in ("frames", "curvature", "crf"):
            for ext in ("svg", "png"):
                path = os.path.join(run, f"{picture}.{ext}")
                check(os.path.getsize(path) > 1000 and path in said, f"{name}: {picture}.{ext} written and named")
        with open(os.path.join(run, "frames.json")) as f:
            seen = {d["view"] for d in json.load(f)["discs"]}
        check(len(seen) == views, f"{name}: {views} projection(s) per frame ({sorted(seen)})")
        pixels_match(run, name)
    # Capsule-shaped carts are drawn as capsules: full colour at a cart's end, beyond a disc of its width, and not
    # beside it, where only its bounding disc (the ring's inner part) reaches.
    run = os.path.join(args.work, "carts-road")
    subprocess.run([args.sim, os.path.join(args.root, "scenarios", "robots", "carts-road.yaml"), "--out", run, "-q"],
                   check=True, timeout=120)
    plot(args.root, run)
    pixels_match(run, "carts-road")
    with open(os.path.join(run, "frames.json")) as f:
        discs = [d for d in json.load(f)["discs"] if d["frame"] == 0 and d["in_view"]]
    a, b = min(discs, key=lambda d: d["x"]), max(discs, key=lambda d: d["x"])
    scale = (b["px"] - a["px"]) / (b["x"] - a["x"])  # pixels per metre
    image = matplotlib.image.imread(os.path.join(run, "frames.png"))
    for d in discs:  # caps of radius 0.6 on a 1.6 m segment along x: the tip is 1.4 m ahead, the side 0.6 m
        want = rgb(d["colour"])
        tip = image[int(round(d["py"])), int(round(d["px"] + 1.2 * scale))][:3]
        side = image[int(round(d["py"] - 1.0 * scale)), int(round(d["px"]))][:3]
        check(max(abs(x - y) for x, y in zip(tip, want)) < 0.08, f"carts-road: cart {d['id']}'s end is drawn")
        check(max(abs(x - y) for x, y in zip(side, want)) > 0.2, f"carts-road: cart {d['id']} is no disc of its length")
    # Capsule unicycles are drawn turned by their heading: full colour near the front cap, off the heading's notch,
    # and not across the middle, where a capsule along +x would be.
    run = os.path.join(args.work, "capsule-unicycles-room")
    subprocess.run([args.sim, os.path.join(args.root, "scenarios", "robots", "capsule-unicycles-room.yaml"), "--out",
                    run, "-q"], check=True, timeout=120)
    plot(args.root, run)
    with open(os.path.join(run, "frames.json")) as f:
        discs = [d for d in json.load(f)["discs"] if d["frame"] == 0 and d["in_view"]]
    with open(os.path.join(run, "trajectories.csv")) as f:
        theta = {r["id"]: float(r["theta"]) for r in csv.DictReader(f) if r["step"] == "0"}
    a, b = min(discs, key=lambda d: d["x"]), max(discs, key=lambda d: d["x"])
    scale = (b["px"] - a["px"]) / (b["x"] - a["x"])
    image = matplotlib.image.imread(os.path.join(run, "frames.png"))

    def pixel(d, along, across):  # metres along and across the heading; image rows grow downward
        t = theta[str(d["id"])]
        dx, dy = along * math.cos(t) - across * math.sin(t), along * math.sin(t) + across * math.cos(t)
        return image[int(round(d["py"] - dy * scale)), int(round(d["px"] + dx * scale))][:3]

    turned = [d for d in discs if abs(math.sin(theta[str(d["id"])])) > 0.5]  # a capsule along x would miss these
    check(len(turned) >= 8, f"capsule-unicycles-room: {len(turned)} bases face well away from x")
    for d in turned:  # caps of radius 0.25 on a 0.7 m segment: the front cap's centre is 0.35 m ahead
        want = rgb(d["colour"])
        check(max(abs(x - y) for x, y in zip(pixel(d, 0.45, 0.15), want)) < 0.08,
              f"capsule-unicycles-room: base {d['id']}'s front is drawn along its heading")
        check(max(abs(x - y) for x, y in zip(pixel(d, 0.0, 0.45), want)) > 0.2,
              f"capsule-unicycles-room: base {d['id']} is no wider than its width across its heading")
    # A failed agent is crossed out from the step it failed.
    run = os.path.join(args.work, "case1-swap")
    with open(os.path.join(run, "events.csv"), "a") as f:
        f.write('6000,6,1,fail,"test"\n')
    plot(args.root, run)
    pixels_match(run, "case1 with agent 1 failed at step 6000", want_failed_black=(1,))
    print(f"pictures: {len(FAILURES)} failed check(s)")
    sys.exit(1 if FAILURES else 0)


if __name__ == "__main__":
    main()
