#!/usr/bin/python3
"""The replay page in headless Chromium: it loads offline without console errors, and a screenshot shows every
agent where trajectories.csv says it is. The controls, the tooltip and the timeline work.

Usage: check_replay.py --sim SWIRL_SIM --root SOURCE --work DIR
"""
import argparse
import csv
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "process"))
from cdp import Browser  # noqa: E402
from harness import check, finish  # noqa: E402

FILL = {"active": (0x1f, 0x77, 0xb4), "arrived": (0x2c, 0xa0, 0x2c), "failed": (0x7f, 0x7f, 0x7f),
        "deadlocked": (0xd6, 0x27, 0x28)}


def close(pixel, rgb, tol=0.08):
    return all(abs(pixel[k] - rgb[k] / 255.0) <= tol for k in range(3))


def main():
    p = argparse.ArgumentParser()
    for a in ("--sim", "--root", "--work"):
        p.add_argument(a, required=True)
    args = p.parse_args()
    os.makedirs(args.work, exist_ok=True)
    run = os.path.join(args.work, "run")
    scene = os.path.join(args.root, "tests", "ros2", "mirror-scene.yaml")  # four discs, a disc, a box, a triangle
    subprocess.run([args.sim, scene, "--out", run, "-q"], check=True, timeout=120)
    subprocess.run([sys.executable, os.path.join(args.root, "scripts", "swirl_replay"), run], check=True, timeout=120)
    page = os.path.join(run, "replay.html")
    html = open(page).read()
    check(not re.search(r"(src|href)\s*=\s*[\"']?(https?:)?//", html), "the page loads nothing from a network")

    rows = {}
    with open(os.path.join(run, "trajectories.csv")) as f:
        for r in csv.DictReader(f):
            rows.setdefault(float(r["time"]), []).append(r)
    with open(os.path.join(run, "events.csv")) as f:
        events = [e for e in csv.DictReader(f) if e.get("event")]
    joined = {e["id"] for e in events if e["event"] in ("join", "admit")}
    timeline_events = len(joined) + sum(e["event"] in ("fail", "leave", "arrive") for e in events)

    with Browser() as b:
        b.navigate("file://" + page + "#t=9&paused")
        check(b.wait_for("window.swirlReady === true", 20), "the page is ready")
        shown = b.evaluate("window.swirlReplay.time")
        check(shown is not None and shown <= 9.0 and shown > 8.5, f"#t=9 shows the frame at t = {shown} s")
        scale, x0, y0 = (float(b.evaluate(f"document.getElementById('view').dataset.{k}")) for k in ("scale", "x0", "y0"))
        height = b.evaluate("document.getElementById('view').height")
        image = b.screenshot()

        def pixel_of(x, y):  # the mapping the page documents: workspace min (-10, -10), y up
            return x0 + (x + 10.0) * scale, height - (y0 + (y + 10.0) * scale)

        at = min(rows, key=lambda t: abs(t - shown))
        right, wrong = 0, 0
        for r in rows[at]:
            px, py = pixel_of(float(r["x"]), float(r["y"]))
            right += close(image[int(round(py)), int(round(px))], FILL[r["status"]])
        check(right == len(rows[at]), f"the screenshot shows all {len(rows[at])} discs, in their status colour, where "
                                      f"trajectories.csv puts them at t = {at} s ({right} found)")
        for r in rows[min(rows)]:  # where the discs were at the start is empty now
            px, py = pixel_of(float(r["x"]), float(r["y"]))
            wrong += close(image[int(round(py)), int(round(px))], FILL[r["status"]])
        check(wrong == 0, f"no disc is drawn where the discs started ({wrong} found)")
        px, py = pixel_of(0.0, 0.0)
        check(close(image[int(py), int(px)], (0x99, 0x99, 0x99)), "the disc obstacle is drawn at (0, 0)")

        # The tooltip: id, status and speed of the disc under the mouse.
        first = rows[at][0]
        px, py = pixel_of(float(first["x"]), float(first["y"]))
        b.mouse_move(px, py)
        tip = b.wait_for("document.getElementById('tooltip').style.display === 'block' && "
                         "document.getElementById('tooltip').textContent", 5) or ""
        speed = (float(first["vx"]) ** 2 + float(first["vy"]) ** 2) ** 0.5
        check(f"agent {first['id']}" in tip and first["status"] in tip and f"{speed:.2f} m/s" in tip,
              f"the tooltip names the agent, its status and speed: '{tip}' (speed {speed:.2f})")

        # Play, speed, pause and scrub.
        b.evaluate("document.getElementById('speed').value = '4'; "
                   "document.getElementById('speed').dispatchEvent(new Event('change'))")
        b.evaluate("document.getElementById('play').click()")
        check(b.wait_for("window.swirlReplay.playing && window.swirlReplay.time > 10.5", 5) is not None,
              "Play at 4x moves the time on")
        b.evaluate("document.getElementById('play').click()")
        paused_at = b.evaluate("window.swirlReplay.time")
        check(b.evaluate("window.swirlReplay.playing") is False, f"Pause stops it (at t = {paused_at} s)")
        b.evaluate("const s = document.getElementById('scrub'); s.value = 0; s.dispatchEvent(new Event('input'))")
        check(b.evaluate("window.swirlReplay.time") == min(rows), "scrubbing to the left end shows t = 0")

        n = b.evaluate("document.querySelectorAll('#events li.event').length")
        check(n == timeline_events, f"the timeline lists every join, failure, leave and arrival ({n} of {timeline_events})")
        b.evaluate("document.querySelector('#events li.arrived').click()")
        arrival = min(float(e["time"]) for e in events if e["event"] == "arrive")
        check(abs(b.evaluate("window.swirlReplay.time") - arrival) < 0.2, "clicking an event seeks to it")
        errors = b.errors()
        check(not errors, f"no console errors: {errors}")
    finish("web.replay")


if __name__ == "__main__":
    main()
