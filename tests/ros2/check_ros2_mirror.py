#!/usr/bin/python3
"""The ROS 2 mirror across vendors: `swirl_world --ros2` (Fast DDS) runs a scene as five processes, and an
independent Cyclone DDS reader (swirl_ros2_echo, built from the same IDL by Cyclone's idlc) subscribes to
rt/swirl/poses and rt/swirl/markers as a ROS 2 node would. What it reads must be what the world recorded.

Usage: check_ros2_mirror.py --bin BUILD --echo ECHO --root SOURCE --domain N --work DIR
"""
import argparse
import json
import math
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "process"))
from harness import check, finish, launch, summary, trajectories  # noqa: E402


def main():
    p = argparse.ArgumentParser()
    for a in ("--bin", "--echo", "--root", "--work"):
        p.add_argument(a, required=True)
    p.add_argument("--domain", type=int, required=True)
    args = p.parse_args()
    os.makedirs(args.work, exist_ok=True)
    scene = os.path.join(args.root, "tests", "ros2", "mirror-scene.yaml")
    out = os.path.join(args.work, "run")

    wanted = 20
    echo_out = open(os.path.join(args.work, "echo.jsonl"), "w+")  # a file, not a pipe: the reader never blocks
    echo = subprocess.Popen([args.echo, str(args.domain), str(wanted), "60"], stdout=echo_out,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        proc = launch(args.root, args.bin, args.domain, scene, out, "--world-arg=--ros2",
                      "--world-arg=--ros2-rate=20",
                      # realtime, four times faster than the clock: about 7 s of wall time, long enough for
                      # discovery across vendors to complete well before the end
                      "--world-arg=--mode=realtime", "--world-arg=--time-scale=4", timeout=150)
        _, err = echo.communicate(timeout=100)
    finally:
        if echo.poll() is None:
            echo.kill()
            echo.wait()
    print(err)
    echo_out.seek(0)
    lines = echo_out.read()
    check(proc.returncode == 0, f"the launcher exited {proc.returncode}")
    check(echo.returncode == 0, f"the Cyclone DDS reader got {wanted} pose arrays and a marker array "
                                f"(exit {echo.returncode})")
    samples = [json.loads(line) for line in lines.splitlines() if line.startswith("{")]
    poses = [s for s in samples if s["topic"] == "poses"]
    markers = [s for s in samples if s["topic"] == "markers"]
    if not poses or not markers:
        finish("ros2.mirror_cross_vendor")

    rows = trajectories(out)
    by_step = {}
    for (step, agent), r in rows.items():
        by_step.setdefault(step, []).append(r)
    times = {round(float(rs[0]["time"]), 6): step for step, rs in by_step.items()}
    ids = [a["id"] for a in summary(out)["agents"]]

    matched, worst, bad_frames, bad_quaternions = 0, 0.0, 0, 0
    for s in poses:
        bad_frames += s["frame_id"] != "world"
        t = round(s["sec"] + s["nanosec"] * 1e-9, 6)
        step = times.get(t)
        if step is None:
            continue
        recorded = [(float(r["x"]), float(r["y"]), float(r["z"])) for r in by_step[step]]
        if len(recorded) != len(s["poses"]):
            worst = math.inf
            continue
        matched += 1
        for got, want in zip(s["poses"], recorded):
            worst = max(worst, max(abs(g - w) for g, w in zip(got[:3], want)))
            bad_quaternions += abs(math.sqrt(sum(q * q for q in got[3:])) - 1.0) > 1e-9
    check(bad_frames == 0, "every PoseArray is in frame 'world'")
    check(matched == len(poses), f"every PoseArray's stamp is a recorded step ({matched} of {len(poses)})")
    check(worst <= 1e-9, f"every pose is the recorded position of that step, in admission order "
                         f"(largest difference {worst:.3g} m)")
    check(bad_quaternions == 0, "every orientation is a unit quaternion")

    m = markers[0]["markers"]
    check(m[0]["action"] == 3, "a MarkerArray starts with DELETEALL")
    by_ns = {}
    for r in m[1:]:
        by_ns.setdefault(r["ns"], []).append(r)
    check(sorted(r["id"] for r in by_ns.get("agents", [])) == sorted(ids),
          f"one 'agents' marker per agent: {sorted(r['id'] for r in by_ns.get('agents', []))}")
    check(all(abs(r["scale"][0] - 1.0) < 1e-12 for r in by_ns.get("agents", [])),
          "each agent marker is a disc of diameter 2 * radius (1 m)")
    ring_ok = True
    for r in by_ns.get("rings", []):
        agent = next(a for a in by_ns["agents"] if a["id"] == r["id"])
        radii = [math.dist(pt[:2], agent["position"][:2]) for pt in r["points"]]
        ring_ok &= bool(radii) and all(abs(x - 1.3) < 1e-6 for x in radii)
    check(len(by_ns.get("rings", [])) == len(ids) and ring_ok,
          "one 'rings' line per agent, at the ring's outer edge rho' = 0.5 + 0.8 m")
    obstacles = by_ns.get("obstacles", [])
    check(sorted((r["id"], r["type"]) for r in obstacles) == [(0, 3), (1, 1), (2, 4)],
          f"the disc, the box and the triangle as CYLINDER, CUBE and LINE_STRIP: "
          f"{sorted((r['id'], r['type']) for r in obstacles)}")
    box = next((r for r in obstacles if r["id"] == 1), None)
    check(box is not None and box["position"][:2] == [-6, 6] and box["scale"][:2] == [2, 2],
          "the box sits at (-6, 6) and is 2 m by 2 m")
    s = summary(out)
    check(all(a["status"] == "arrived" for a in s["agents"]), "the run itself completed: every agent arrived")
    finish("ros2.mirror_cross_vendor")


if __name__ == "__main__":
    main()
