#!/usr/bin/python3
"""Runs a scene of robots (scenarios/robots/) through swirl_sim and checks, from the run directory as a user would:
every agent arrives, no two bodies overlap and no body enters an obstacle (as swirl measured them, and again by
FCL between the true shapes with swirl_audit, which must also find a collision planted in a copy of the record),
and at every recorded step every
command keeps its model's limits: |a| <= max_acceleration; for a unicycle |v| <= max_speed, |omega| <=
max_turn_rate, v >= 0 without reverse, the changes of v and omega within the accelerations, and no sideways slip
(each step runs along the heading).

Usage: check_robot_scene.py SCENE.yaml --sim SWIRL_SIM --audit SWIRL_AUDIT --work DIR
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

import yaml

FAILURES = []
UNLIMITED = float("inf")


def check(condition, message):
    print(("ok   " if condition else "FAIL ") + message)
    if not condition:
        FAILURES.append(message)


def limit(value):
    return UNLIMITED if value in (None, "none") else float(value)


def limits_of(scene, summary):
    """Each agent's model (from summary.json) and limits (the scene's, `none` for unlimited)."""
    defaults = scene.get("agent_defaults") or {}
    models = {str(a["id"]): a["model"] for a in summary["agents"]}
    out = {}
    for a in scene["agents"]:
        own = a.get("dynamics") or {}
        d = dict(own) if "model" in own else {**(defaults.get("dynamics") or {}), **own}
        out[str(a["id"])] = {"model": models[str(a["id"])], "reverse": d.get("reverse", False),
                             "max_speed": limit(a.get("max_speed", defaults.get("max_speed"))),
                             **{k: limit(d.get(k)) for k in ("max_acceleration", "max_turn_rate",
                                                             "max_angular_acceleration")}}
    return out


def audit(program, scene_path, out, scene, summary):
    """swirl_audit measures the run again with FCL: no collision, and FCL's least distances are swirl's. Then two
    copies of the record's first step, one with agent B moved onto agent A, one with A's centre put on an
    obstacle's boundary: it must find each collision."""
    report = os.path.join(out, "audit.json")
    proc = subprocess.run([program, scene_path, out, "--json", report], capture_output=True, text=True, timeout=600)
    sys.stdout.write(proc.stdout + proc.stderr)
    check(proc.returncode == 0, f"swirl_audit exited {proc.returncode}")
    with open(report) as f:
        fcl = json.load(f)
    check(fcl["body_collisions"] == 0 and fcl["obstacle_collisions"] == 0,
          f"FCL: {fcl['body_collisions']} body and {fcl['obstacle_collisions']} obstacle collisions over "
          f"{fcl['steps']} steps")
    check(fcl["rows"] == summary_rows(out), f"FCL measured every recorded row ({fcl['rows']})")
    own = os.path.join(out, "audit-own-scenario.json")  # the run's own copy of its scenario, by default
    proc = subprocess.run([program, out, "--json", own], capture_output=True, text=True, timeout=600)
    with open(own) as f:
        check(proc.returncode == 0 and json.load(f) == fcl,
              "swirl_audit RUN_DIR (the run's scenario.yaml) finds the same")
    # swirl measures the gaps within each body's sensing range; within it the least gap is the least of all.
    ring = min(a["sensing_range"] for a in summary["agents"])
    for key, ours in (("least_body_distance", summary["min_separation"]),
                      ("least_obstacle_distance", summary.get("min_obstacle_clearance"))):
        if ours is not None and ours < ring:
            check(fcl[key] is not None and abs(fcl[key] - ours) <= 1e-6,
                  f"FCL's {key} {fcl[key]} m is swirl's {ours:.9f} m")

    with open(os.path.join(out, "trajectories.csv")) as f:
        header = f.readline()
        first = []
        for line in f:
            if not line.startswith("0,"):
                break
            first.append(line.split(","))
    planted = [("agent", lambda rows: rows[1].__setitem__(slice(4, 7), rows[0][4:7]))]
    wall = next((o for o in scene.get("obstacles") or [] if o["type"] == "wall"), None)
    if wall is not None:
        point = [str(v) for v in wall["point"]] + ["0"] * (3 - len(wall["point"]))
        planted.append(("obstacle", lambda rows: rows[0].__setitem__(slice(4, 7), point)))
    for what, plant in planted:
        rows = [list(r) for r in first]
        plant(rows)
        doctored = os.path.join(out, f"planted-{what}")
        os.makedirs(doctored, exist_ok=True)
        with open(os.path.join(doctored, "trajectories.csv"), "w") as f:
            f.write(header + "".join(",".join(r) for r in rows))
        found = os.path.join(doctored, "audit.json")
        proc = subprocess.run([program, scene_path, doctored, "--json", found], capture_output=True, text=True,
                              timeout=60)
        with open(found) as f:
            planted_fcl = json.load(f)
        # Agent B on agent A: a body collision. A's centre on a wall: a collision with it (and maybe a neighbour).
        hit = planted_fcl["body_collisions"] >= 1 if what == "agent" else planted_fcl["obstacle_collisions"] >= 1
        check(proc.returncode == 3 and hit and "first collision: step 0:" in proc.stdout,
              f"swirl_audit finds the planted {what} collision (exit {proc.returncode}): {proc.stdout.strip()}")


def summary_rows(out):
    with open(os.path.join(out, "trajectories.csv")) as f:
        return sum(1 for _ in f) - 1


def main():
    p = argparse.ArgumentParser()
    p.add_argument("scene")
    p.add_argument("--sim", required=True)
    p.add_argument("--audit", required=True)
    p.add_argument("--work", required=True)
    args = p.parse_args()
    name = os.path.splitext(os.path.basename(args.scene))[0]
    out = os.path.join(args.work, name)
    proc = subprocess.run([args.sim, args.scene, "--out", out, "-q"], capture_output=True, text=True, timeout=600)
    sys.stdout.write(proc.stdout + proc.stderr)
    check(proc.returncode == 0, f"swirl_sim exited {proc.returncode}")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(args.scene) as f:
        scene = yaml.safe_load(f)
    dt = scene["run"]["dt"]
    statuses = [a["status"] for a in summary["agents"]]
    check(statuses.count("arrived") == len(statuses), f"{statuses.count('arrived')} of {len(statuses)} arrived")
    check(summary["overlaps"] == 0, f"{summary['overlaps']} overlap pair-steps (min separation "
                                    f"{summary['min_separation']:.4f} m)")
    check(summary["obstacle_overlaps"] == 0, f"{summary['obstacle_overlaps']} obstacle overlaps")

    audit(args.audit, args.scene, out, scene, summary)

    limits = limits_of(scene, summary)
    worst = {"a": 0.0, "v": 0.0, "omega": 0.0, "dv": 0.0, "domega": 0.0, "backwards": 0, "slip": 0.0, "mean": 0.0}
    last = {}  # a unicycle's last (v, omega, theta, x, y); a double integrator's last position
    rows = 0
    with open(os.path.join(out, "trajectories.csv")) as f:
        for r in csv.DictReader(f):
            rows += 1
            d = limits[r["id"]]
            model = d["model"]
            amax = d["max_acceleration"]
            x, y, z = float(r["x"]), float(r["y"]), float(r["z"])
            if model == "double_integrator":
                a = math.sqrt(sum(float(r[k]) ** 2 for k in ("ax", "ay", "az")))
                worst["a"] = max(worst["a"], a / amax)
                if r["id"] in last:  # the mean velocity of a step, (v + w) / 2, is within max_speed as v and w are
                    px, py, pz = last[r["id"]]
                    worst["mean"] = max(worst["mean"], math.dist((x, y, z), (px, py, pz)) / dt / d["max_speed"])
                last[r["id"]] = (x, y, z)
            if model != "unicycle":
                continue
            v, omega, theta = float(r["v"]), float(r["omega"]), float(r["theta"])
            worst["v"] = max(worst["v"], abs(v) / d["max_speed"])
            worst["omega"] = max(worst["omega"], abs(omega) / d["max_turn_rate"])
            if v < 0 and not d["reverse"]:
                worst["backwards"] += 1
            # Every robot starts at rest: its first command is checked against (0, 0).
            pv, pomega, ptheta, px, py = last.get(r["id"], (0.0, 0.0, theta, x, y))
            worst["dv"] = max(worst["dv"], abs(v - pv) / (amax * dt))
            worst["domega"] = max(worst["domega"], abs(omega - pomega) / (d["max_angular_acceleration"] * dt))
            step = math.hypot(x - px, y - py)
            # The chord of an arc runs along the mean heading: on steps of 1e-7 m or more, where the positions'
            # rounding (about 1e-14 m) turns the chord by less than 1e-6.
            if step > 1e-7:
                mean = ptheta + 0.5 * pomega * dt
                worst["slip"] = max(worst["slip"], abs(math.sin(math.atan2(y - py, x - px) - mean)))
            last[r["id"]] = (v, omega, theta, x, y)
    check(rows > 0, f"{rows} trajectory rows")
    tolerance = 1 + 1e-9  # a change of v or omega is a difference of two rounded numbers
    check(worst["a"] <= 1.0, f"|a| / max_acceleration at most {worst['a']:.12f}")
    check(worst["mean"] <= tolerance, f"a double integrator's mean speed over a step / max_speed at most {worst['mean']:.12f}")
    check(worst["v"] <= 1.0, f"|v| / max_speed at most {worst['v']:.12f}")
    check(worst["omega"] <= 1.0, f"|omega| / max_turn_rate at most {worst['omega']:.12f}")
    check(worst["dv"] <= tolerance, f"|dv/dt| / max_acceleration at most {worst['dv']:.12f}")
    check(worst["domega"] <= tolerance, f"|d omega/dt| / max_angular_acceleration at most {worst['domega']:.12f}")
    check(worst["backwards"] == 0, f"{worst['backwards']} rows in reverse without reverse: true")
    check(worst["slip"] <= 1e-6, f"sideways slip (sine of the step against the heading) at most {worst['slip']:.2e}")
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
