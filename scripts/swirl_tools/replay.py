"""swirl_replay RUN_DIR [-o FILE]: one self-contained HTML page that replays a run (docs/recording.md).

The page opens offline: no network, no external script. It has play, pause, scrub and speed controls, trails,
a tooltip on each agent (id, status, speed) and the events on a timeline (joined, failed, left, arrived).
3-D runs are shown as the x-y projection. The URL fragment sets the start: replay.html#t=12.5&paused.
Writes RUN_DIR/replay.html by default. Uses Debian's python3-yaml.
"""
import argparse
import csv
import io
import json
import math
import os

import swirl_tools
from swirl_tools.runs import NotARun, Run, body_outline, complete_trajectory_text


MAX_FRAMES = 2000
STATUS_CODES = {"active": 0, "arrived": 1, "failed": 2, "left": 3, "deadlocked": 4, "rejected": 5}
TIMELINE_KINDS = {"join": "joined", "admit": "joined", "fail": "failed", "leave": "left", "arrive": "arrived"}


def fail(message):
    swirl_tools.fail("swirl_replay", message)


def obstacles_of(scenario):
    out = []
    for o in scenario.get("obstacles") or []:
        kind = o.get("type")
        if kind in ("circle", "sphere"):
            out.append({"type": "circle", "center": o["center"][:2], "radius": o["radius"]})
        elif kind == "box":
            out.append({"type": "box", "min": o["min"][:2], "max": o["max"][:2]})
        elif kind == "polygon":
            out.append({"type": "polygon", "vertices": [v[:2] for v in o["vertices"]]})
        elif kind == "wall":
            out.append({"type": "wall", "point": o["point"][:2], "normal": o["normal"][:2]})
    return out


def frames_of(path, ids, max_frames, unicycles=()):
    """(times, frames): the steps, in order, keeping every k-th so that at most max_frames remain, and always the
    last. A frame has, per agent id, [x, y, status code, speed], with the heading [rad] after them for the ids in
    `unicycles`, or None where the agent is not in the run."""
    slot = {i: k for k, i in enumerate(ids)}
    header, body = complete_trajectory_text(path)
    steps = {}
    for r in csv.DictReader(io.StringIO(header + "\n" + body)):
        steps.setdefault(int(r["step"]), []).append(r)
    order = sorted(steps)
    stride = max(1, math.ceil(len(order) / max_frames))
    kept = order[::stride]
    if order and kept[-1] != order[-1]:
        kept.append(order[-1])
    times, frames = [], []
    for s in kept:
        frame = [None] * len(ids)
        for r in steps[s]:
            k = slot.get(int(r["id"]))
            if k is None or r["status"] in ("left", "rejected"):
                continue
            speed = math.sqrt(float(r["vx"]) ** 2 + float(r["vy"]) ** 2 + float(r["vz"]) ** 2)
            frame[k] = [round(float(r["x"]), 4), round(float(r["y"]), 4), STATUS_CODES.get(r["status"], 0),
                        round(speed, 4)]
            if int(r["id"]) in unicycles and "theta" in r:
                frame[k].append(round(float(r["theta"]), 4))
        times.append(float(steps[s][0]["time"]))
        frames.append(frame)
    return times, frames


def timeline(events_csv):
    """The events on the page's timeline: joined (once), failed, left, arrived."""
    events = []
    for e in events_csv:
        kind = TIMELINE_KINDS.get(e.get("event"))
        if kind and not (e["event"] == "admit" and any(
                x["id"] == int(e["id"]) and x["kind"] == "joined" for x in events)):
            events.append({"time": float(e["time"]), "id": int(e["id"]), "kind": kind, "detail": e["detail"]})
    return events


def template_path():
    """replay_template.html: in scripts/ of the source tree, or in share/swirl of an installed prefix."""
    here = os.path.dirname(os.path.abspath(__file__))
    for t in (os.path.join(here, "..", "replay_template.html"),  # scripts/swirl_tools/../
              os.path.join(here, "..", "..", "replay_template.html")):  # share/swirl/python/swirl_tools/../../
        if os.path.isfile(t):
            return t
    fail(f"replay_template.html is in neither {os.path.dirname(here)} nor {os.path.dirname(os.path.dirname(here))}")


def main():
    p = argparse.ArgumentParser(prog="swirl_replay", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run_dir")
    p.add_argument("-o", "--out", help="the page to write (default RUN_DIR/replay.html)")
    p.add_argument("--max-frames", type=int, default=MAX_FRAMES, help="at most this many frames (default 2000)")
    args = p.parse_args()
    try:
        run = Run(args.run_dir, need=("trajectories.csv", "summary.json", "scenario.yaml"))
    except NotARun as e:
        fail(str(e))
    if args.max_frames < 2:
        fail(f"--max-frames {args.max_frames}: must be >= 2")
    agents = run.summary["agents"]
    ids = [a["id"] for a in agents]
    unicycles = {a["id"] for a in agents if a.get("model") == "unicycle"}
    times, frames = frames_of(os.path.join(run.path, "trajectories.csv"), ids, args.max_frames, unicycles)
    events = timeline(run.events)
    ws = run.scenario.get("workspace") or {}
    payload = {
        "name": run.summary.get("scenario", ""),
        "dimension": run.summary.get("dimension", 2),
        "workspace": {"min": (ws.get("min") or [-10, -10])[:2], "max": (ws.get("max") or [10, 10])[:2]},
        "obstacles": obstacles_of(run.scenario),
        "agents": [{"id": a["id"], "radius": a.get("radius", 1.0),
                    "ring": a.get("radius", 1.0) + a.get("sensing_range", 0.0),
                    "goal": (a.get("goal") or [0, 0])[:2], "target": a.get("target_radius", 0.0),
                    "finish": (a.get("finish_direction") or [0, 0, 0])[:2],
                    "outline": [[round(dx, 4), round(dy, 4)] for dx, dy in body_outline(a) or []]} for a in agents],
        "times": times,
        "frames": frames,
        "events": events,
    }
    with open(template_path()) as f:
        page = f.read()
    blob = json.dumps(payload, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
    page = page.replace("/*SWIRL_DATA*/null", blob).replace("SWIRL_TITLE", payload["name"] or "swirl run")
    out = args.out or os.path.join(run.path, "replay.html")
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        f.write(page)
    os.replace(tmp, out)
    print(f"wrote {out} ({len(frames)} frames, {len(ids)} agents, {len(events)} events)")
    return 0
