#!/usr/bin/python3
"""Runs one of the paper's experiments through swirl_sim and checks what the paper claims and what holds.

Usage: check_paper_case.py CASE --sim SWIRL_SIM --scenarios DIR --work DIR
Each check reads the run directory (summary.json, trajectories.csv, events.csv), as a user would.
Measured numbers go to WORK/CASE/measured.json for docs/paper-results.md.
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys

FAILURES = []


def check(condition, message):
    print(("ok   " if condition else "FAIL ") + message)
    if not condition:
        FAILURES.append(message)


def simulate(args, scenario_path, out_dir, extra=()):
    cmd = [args.sim, scenario_path, "--out", out_dir, *extra]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=240)
    sys.stdout.write(proc.stdout)
    sys.stderr.write(proc.stderr)
    if proc.returncode != 0:
        print(f"FAIL {' '.join(cmd)} exited {proc.returncode}")
        sys.exit(1)
    with open(os.path.join(out_dir, "summary.json")) as f:
        return json.load(f)


def trajectories(out_dir):
    rows = {}
    with open(os.path.join(out_dir, "trajectories.csv")) as f:
        for r in csv.DictReader(f):
            rows.setdefault(int(r["id"]), []).append(r)
    return rows


def events(out_dir):
    with open(os.path.join(out_dir, "events.csv")) as f:
        return list(csv.DictReader(f))


def vec(r, prefix):
    return [float(r[prefix + c]) for c in "xyz"]


def norm(v):
    return math.sqrt(sum(c * c for c in v))


def agents_by_id(summary):
    return {a["id"]: a for a in summary["agents"]}


def all_arrived_without_contact(summary):
    statuses = {a["id"]: a["status"] for a in summary["agents"]}
    check(all(s == "arrived" for s in statuses.values()), f"every agent arrived: {statuses}")
    check(summary["overlaps"] == 0, f"no overlap (pair-steps with overlap: {summary['overlaps']})")
    if len(statuses) > 1:
        check(summary["min_separation"] is not None and summary["min_separation"] > 0,
              f"min separation {summary['min_separation']} > 0")


def variant(scenario_path, work, name, substitutions):
    with open(scenario_path) as f:
        text = f.read()
    for old, new in substitutions:
        if old not in text:
            print(f"FAIL {scenario_path} has no '{old}' to vary")
            sys.exit(1)
        text = text.replace(old, new)
    path = os.path.join(work, name + ".yaml")
    with open(path, "w") as f:
        f.write(text)
    return path


def case1(args, work):
    s = simulate(args, os.path.join(args.scenarios, "case1-swap.yaml"), work)
    all_arrived_without_contact(s)
    rows = trajectories(work)[2]
    active = [float(r["time"]) for r in rows if norm(vec(r, "ucr")) + norm(vec(r, "uct")) > 0]
    check(bool(active), "the CRF switched on during the conflict")
    if active:
        last = max(active)
        arrival = agents_by_id(s)[2]["arrival_time"]
        check(last < arrival - 2.0, f"the CRF is zero from t = {last:.3f} s, well before arrival at {arrival:.3f} s (figure 14)")
        after = [r for r in rows if float(r["time"]) > last]
        check(all(norm(vec(r, "ucr")) == 0 and norm(vec(r, "uct")) == 0 for r in after),
              f"every one of the {len(after)} rows after the conflict has zero CRF terms")
    return {"min_separation": s["min_separation"], "arrival_time": agents_by_id(s)[1]["arrival_time"],
            "max_curvature": agents_by_id(s)[1]["max_curvature"]}


def case2_profiles(args, work):
    measured = {}
    for profile in ("linear", "sinusoidal", "exponential"):
        out = os.path.join(work, profile)
        s = simulate(args, os.path.join(args.scenarios, f"case2-{profile}.yaml"), out)
        all_arrived_without_contact(s)
        measured[profile] = {"max_curvature": max(a["max_curvature"] for a in s["agents"]),
                             "min_separation": s["min_separation"], "time": s["time"]}
    k = {p: m["max_curvature"] for p, m in measured.items()}
    print("max curvature:", k, "(the paper: linear 0.0363, sinusoidal 0.01434, exponential 0.00144)")
    check(k["exponential"] < k["linear"] and k["exponential"] < k["sinusoidal"],
          "the exponential profile gives the smallest curvature")
    return measured


def case2_delta(args, work):
    base = os.path.join(args.scenarios, "case2-linear.yaml")
    measured = {}
    for delta in (0.5, 1.0, 1.5, 2.0, 3.0):
        path = variant(base, work, f"delta-{delta}", [("delta: 1.5", f"delta: {delta}")])
        s = simulate(args, path, os.path.join(work, f"delta-{delta}"))
        all_arrived_without_contact(s)
        measured[delta] = max(a["max_curvature"] for a in s["agents"])
    print("max curvature against delta:", measured)
    values = [measured[d] for d in sorted(measured)]
    check(all(b < a for a, b in zip(values, values[1:])), "the curvature falls as delta grows (figure 16)")
    return {str(d): v for d, v in measured.items()}


def case3(args, work):
    s = simulate(args, os.path.join(args.scenarios, "case3-swap-3d.yaml"), work)
    all_arrived_without_contact(s)
    check(s["dimension"] == 3, "the run is 3-D")
    rows = trajectories(work)[1]
    z = [float(r["z"]) for r in rows]
    check(max(z) - min(z) > 3.0, f"the path climbs through z ({min(z):.2f} to {max(z):.2f})")
    return {"min_separation": s["min_separation"], "time": s["time"]}


def case4(args, work, non_cooperative):
    name = "case4-triangle-d2-non-cooperative" if non_cooperative else "case4-triangle-all-cooperative"
    s = simulate(args, os.path.join(args.scenarios, name + ".yaml"), work)
    all_arrived_without_contact(s)
    rows = trajectories(work)[2]
    start, goal = vec(rows[0], ""), vec(rows[-1], "")
    line = [g - a for a, g in zip(start, goal)]
    length = norm(line)
    deviation = 0.0
    for r in rows:
        p = [c - a for c, a in zip(vec(r, ""), start)]
        t = sum(pc * lc for pc, lc in zip(p, line)) / (length * length)
        deviation = max(deviation, norm([pc - t * lc for pc, lc in zip(p, line)]))
    if non_cooperative:
        check(deviation < 1e-9, f"D2 ignores the CRF: its path is straight (largest deviation {deviation:.2e} m)")
    else:
        check(deviation > 0.1, f"a cooperative D2 makes room (largest deviation {deviation:.3f} m)")
    return {"min_separation": s["min_separation"], "time": s["time"], "d2_deviation": deviation}


def case5(args, work, paper):
    s = simulate(args, os.path.join(args.scenarios, "case5-lanes-paper.yaml" if paper else "case5-lanes.yaml"), work)
    all_arrived_without_contact(s)
    a = agents_by_id(s)
    left_movers, right_movers = (1, 2, 3, 4), (5, 6, 7, 8)
    ly = {i: a[i]["final_position"][1] for i in left_movers}
    ry = {i: a[i]["final_position"][1] for i in right_movers}
    check(all(y > 0 for y in ly.values()), f"the left-movers form the upper lane: y = {ly}")
    check(all(y < 0 for y in ry.values()), f"the right-movers form the lower lane: y = {ry}")
    check(all(a[i]["final_position"][0] < -8.9 for i in left_movers) and
          all(a[i]["final_position"][0] > 8.9 for i in right_movers), "the groups passed each other")
    # The paper's rail guard (eq. 46: 30 * penetration, epsilon 0) is soft: report how far discs press into it.
    # With swirl's safety filter no disc touches a rail.
    print(f"rail clearance: min {s['min_obstacle_clearance']:.4f} m over {s['obstacle_overlaps']} agent-rail pair-steps in contact")
    if paper:
        check(s["obstacle_overlaps"] > 0 and s["min_obstacle_clearance"] < -0.05,
              "the paper's soft rail guard lets discs press into the rails")
    else:
        check(s["obstacle_overlaps"] == 0 and s["min_obstacle_clearance"] >= 0.0,
              f"with the safety filter no disc enters a rail (min clearance {s['min_obstacle_clearance']:.2e} m)")
    return {"min_separation": s["min_separation"], "time": s["time"],
            "min_rail_clearance": s["min_obstacle_clearance"], "rail_contact_pair_steps": s["obstacle_overlaps"],
            "final_y": {str(k): v for k, v in {**ly, **ry}.items()}}


def case5_kill_sweep(args, work):
    """Case 5 with one agent killed at a seeded random time, 20 schedules, through scripts/kill_sweep.py, each given
    400 s (a survivor slowed by the dead body may need longer than the scenario's 40 s): nothing overlaps in any of
    them, every victim is recorded failed, and every survivor gets past the dead body (the rails are 6 m apart, so
    the road beside a dead disc 2 m across is at least 2 m wide on one side)."""
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    out = os.path.join(work, "sweep.json")
    proc = subprocess.run([sys.executable, os.path.join(root, "scripts", "kill_sweep.py"),
                           os.path.join(args.scenarios, "case5-lanes.yaml"), "--runs", "20", "--seed", "2024",
                           "--duration", "400",
                           "--bin", os.path.dirname(args.sim), "--json", out], capture_output=True, text=True,
                          timeout=600)
    print(proc.stdout[-3000:], proc.stderr[-2000:])
    check(proc.returncode == 0, f"kill_sweep.py exited {proc.returncode}")
    with open(out) as f:
        sweep = json.load(f)
    for r in sweep["runs"]:
        kill = f"kill {r['victim']}@{r['time']}"
        check(r["overlaps"] == 0 and r["obstacle_overlaps"] == 0,
              f"{kill}: no overlap ({r['overlaps']} agent, {r['obstacle_overlaps']} obstacle pair-steps)")
        check(r["fates"][str(r["victim"])] == "failed", f"{kill}: the victim is recorded failed")
    check(sweep["arrived"] == sweep["survivors"], f"{sweep['arrived']} of {sweep['survivors']} survivors arrived")
    return {"survivors": sweep["survivors"], "arrived": sweep["arrived"]}


def verdict_holds_with_a_longer_window(args, work, name, deadlocked_ids):
    """Runs the same scene with the detector's window ten times as long (and time for it): the agents called
    deadlocked are called so again, for the same kind of reason, and none of them arrived on the way."""
    with open(os.path.join(args.scenarios, name + ".yaml")) as f:
        text = f.read()
    window = float(re.search(r"deadlock_window: ([0-9.]+)", text).group(1))
    longer = re.sub(r"deadlock_window: [0-9.]+", f"deadlock_window: {10 * window:g}", text)
    longer = re.sub(r"duration: [0-9.]+", f"duration: {30 * window:g}", longer)
    path = os.path.join(work, name + "-window-x10.yaml")
    with open(path, "w") as f:
        f.write(longer)
    out = os.path.join(work, "window-x10")
    s = simulate(args, path, out, ("--no-trajectories",))
    st = {a["id"]: a["status"] for a in s["agents"]}
    check(all(st[i] == "deadlocked" for i in deadlocked_ids),
          f"with a {10 * window:g} s window the verdict holds: {st}")
    ev = events(out)
    arrived = sorted({int(e["id"]) for e in ev if e["event"] == "arrive" and int(e["id"]) in deadlocked_ids})
    check(not arrived, f"and none of {sorted(deadlocked_ids)} arrived on the way ({arrived})")
    first = {int(e["id"]): e["detail"].split(":")[0] for e in reversed(events(work)) if e["event"] == "deadlock"}
    again = {int(e["id"]): e["detail"].split(":")[0] for e in reversed(ev) if e["event"] == "deadlock"}
    check(all(first.get(i) == again.get(i) for i in deadlocked_ids),
          f"for the same reason: {first} and {again}")


def case6(args, work, circulation):
    name = "case6-circulation" if circulation else "case6-no-circulation"
    s = simulate(args, os.path.join(args.scenarios, name + ".yaml"), work)
    a = agents_by_id(s)
    check(s["overlaps"] == 0, f"no overlap ({s['overlaps']})")
    rows = trajectories(work)
    holders = range(1, 8)
    displaced = max(norm([c - g for c, g in zip(vec(r, ""), vec(rows[i][0], ""))]) for i in holders for r in rows[i])
    if circulation:
        check(a[8]["status"] == "arrived", f"with circulation D8 reaches C8 ({a[8]['status']})")
        check(displaced > 0.2, f"D8 pushed the holders aside on its way (up to {displaced:.3f} m)")
        check(all(a[i]["status"] == "arrived" for i in holders),
              "D1-D7 are back at their places: " + str({i: a[i]["status"] for i in holders}))
    else:
        check(a[8]["status"] == "deadlocked", f"without circulation D8 is deadlocked ({a[8]['status']})")
        dist = norm([c - g for c, g in zip(a[8]["final_position"], [9, 0, 0])])
        check(dist > 3.0, f"D8 is stuck {dist:.2f} m from C8")
        with open(os.path.join(args.scenarios, name + ".yaml")) as f:
            duration = float(re.search(r"duration: ([0-9.]+)", f.read()).group(1))
        check(s["time"] < duration, f"the deadlock ended the run at t = {s['time']:.1f} s, before the {duration:.0f} s time-out")
        check(any(e["event"] == "deadlock" and e["id"] == "8" for e in events(work)), "events.csv says D8 deadlocked")
        verdict_holds_with_a_longer_window(args, work, name, [8])
    return {"d8_status": a[8]["status"], "time": s["time"], "holders_displaced": displaced}


def circle(args, work, n):
    s = simulate(args, os.path.join(args.scenarios, f"circle-{n}.yaml"), work)
    all_arrived_without_contact(s)
    return {"min_separation": s["min_separation"], "time": s["time"]}


def integrators(args, work):
    path = os.path.join(args.scenarios, "case1-swap.yaml")
    rk4 = simulate(args, path, os.path.join(work, "rk4"), ["--integrator", "rk4"])
    euler = simulate(args, path, os.path.join(work, "euler"), ["--integrator", "euler"])
    all_arrived_without_contact(euler)
    k_rk4 = rk4["agents"][0]["max_curvature"]
    k_euler = euler["agents"][0]["max_curvature"]
    check(abs(k_euler - k_rk4) < 0.05 * k_rk4, f"Euler and RK4 agree on the curvature: {k_euler:.4f} vs {k_rk4:.4f}")
    check(abs(euler["min_separation"] - rk4["min_separation"]) < 0.01,
          f"and on the min separation: {euler['min_separation']:.4f} vs {rk4['min_separation']:.4f}")
    return {"euler_max_curvature": k_euler, "rk4_max_curvature": k_rk4}


def no_obstacle_contact(s):
    check(s["obstacle_overlaps"] == 0, f"no contact with an obstacle (agent-obstacle pair-steps: {s['obstacle_overlaps']})")


def fig8(args, work):
    path = os.path.join(args.scenarios, "fig8-unknown-clutter.yaml")
    s = simulate(args, path, os.path.join(work, "harmonic"))
    all_arrived_without_contact(s)
    no_obstacle_contact(s)
    replans = s["agents"][0]["replans"]
    check(replans >= 1, f"it re-planned as it discovered the obstacles: {replans} re-plans")
    # The same scene with the attractor instead: it walks into the U and stays there.
    trap = variant(path, work, "attractor", [("kind: harmonic, map: unknown, cell: 0.25, kg: 0.5, max_speed: 1",
                                             "kind: attractor, kg: 0.5, max_speed: 1")])
    t = simulate(args, trap, os.path.join(work, "attractor"))
    check(t["agents"][0]["status"] == "deadlocked", f"an attractor in its place is trapped ({t['agents'][0]['status']})")
    return {"time": s["time"], "replans": replans, "path_length": s["agents"][0]["path_length"],
            "min_obstacle_clearance": s["min_obstacle_clearance"], "attractor": t["agents"][0]["status"]}


def case7(args, work):
    s = simulate(args, os.path.join(args.scenarios, "case7-swap-unknown-clutter.yaml"), work)
    all_arrived_without_contact(s)
    no_obstacle_contact(s)
    replans = {a["id"]: a["replans"] for a in s["agents"]}
    check(all(r >= 1 for r in replans.values()), f"each built its field from its own sensing: re-plans {replans}")
    return {"time": s["time"], "replans": replans, "min_separation": s["min_separation"]}


def case8(args, work):
    name = "case8-tight-passage"
    s = simulate(args, os.path.join(args.scenarios, name + ".yaml"), work)
    st = {a["id"]: a["status"] for a in s["agents"]}
    check(all(v == "deadlocked" for v in st.values()), f"both robots are reported deadlocked: {st}")
    with open(os.path.join(args.scenarios, name + ".yaml")) as f:
        duration = float(re.search(r"duration: ([0-9.]+)", f.read()).group(1))
    check(s["time"] < duration, f"said so at t = {s['time']:.1f} s, long before the {duration:.0f} s time-out")
    check(sum(e["event"] == "deadlock" for e in events(work)) >= 2, "events.csv records both deadlocks")
    check(s["overlaps"] == 0, "and they never collided")
    verdict_holds_with_a_longer_window(args, work, name, [1, 2])
    return {"time": s["time"], "statuses": st}


def case3d(args, work):
    s = simulate(args, os.path.join(args.scenarios, "case3d-swap-boxes.yaml"), work)
    all_arrived_without_contact(s)
    no_obstacle_contact(s)
    check(s["dimension"] == 3, "the run is 3-D")
    return {"time": s["time"], "min_separation": s["min_separation"], "min_obstacle_clearance": s["min_obstacle_clearance"]}


def case3d_unknown(args, work):
    s = simulate(args, os.path.join(args.scenarios, "case3d-swap-boxes-unknown.yaml"), work)
    all_arrived_without_contact(s)
    no_obstacle_contact(s)
    check(s["dimension"] == 3, "the run is 3-D")
    replans = {a["id"]: a["replans"] for a in s["agents"]}
    check(all(r >= 1 for r in replans.values()), f"each built its field from its own sensing: re-plans {replans}")
    return {"time": s["time"], "replans": replans, "min_separation": s["min_separation"],
            "min_obstacle_clearance": s["min_obstacle_clearance"]}


def still_body_pressed(args, work):
    """A body that does not give way (docs/reliability.md): agent 109 holds still and does not react, and agent
    117, whose saturated PRF outweighs its CRF at contact, presses 0.85 m into it without the contact guard. No
    cooperative agent may press deeper than one step's travel at top speed (1 m/s for dt 0.05 s)."""
    findings = os.path.join(os.path.dirname(os.path.abspath(args.scenarios)), "findings")
    s = simulate(args, os.path.join(findings, "still-body-pressed.yaml"), work)
    rows = trajectories(work)
    still = {r["step"]: vec(r, "") for r in rows[109]}
    worst = 0.0
    for i, path in rows.items():
        for r in path:
            if i != 109 and r["step"] in still:
                worst = max(worst, 1.0 - norm([a - b for a, b in zip(vec(r, ""), still[r["step"]])]))  # radii 0.5, 0.5
    check(worst <= 0.05, f"no agent pressed into the still body deeper than 0.05 m (deepest {worst:.3f} m)")
    check(s["min_separation"] > -0.05, f"no pair of discs overlaps by more than 0.05 m ({s['min_separation']:.3f} m)")
    return {"min_separation": s["min_separation"], "deepest_into_still_body": worst, "overlaps": s["overlaps"]}


CASES = {
    "fig8-unknown-clutter": fig8,
    "case7-swap-unknown-clutter": case7,
    "case8-tight-passage": case8,
    "case3d-swap-boxes": case3d,
    "case3d-swap-boxes-unknown": case3d_unknown,
    "case1-swap": case1,
    "case2-profiles": case2_profiles,
    "case2-delta": case2_delta,
    "case3-swap-3d": case3,
    "case4-triangle-all-cooperative": lambda a, w: case4(a, w, False),
    "case4-triangle-d2-non-cooperative": lambda a, w: case4(a, w, True),
    "case5-lanes": lambda a, w: case5(a, w, False),
    "case5-lanes-paper": lambda a, w: case5(a, w, True),
    "case5-kill-sweep": case5_kill_sweep,
    "case6-no-circulation": lambda a, w: case6(a, w, False),
    "case6-circulation": lambda a, w: case6(a, w, True),
    "circle-8": lambda a, w: circle(a, w, 8),
    "circle-16": lambda a, w: circle(a, w, 16),
    "circle-32": lambda a, w: circle(a, w, 32),
    "integrators": integrators,
    "still-body-pressed": still_body_pressed,
}


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("case", choices=sorted(CASES))
    p.add_argument("--sim", required=True)
    p.add_argument("--scenarios", required=True)
    p.add_argument("--work", required=True)
    args = p.parse_args()
    work = os.path.join(args.work, args.case)
    os.makedirs(work, exist_ok=True)
    measured = CASES[args.case](args, work)
    with open(os.path.join(work, "measured.json"), "w") as f:
        json.dump(measured, f, indent=2)
    print(f"{args.case}: {len(FAILURES)} failed check(s)")
    sys.exit(1 if FAILURES else 0)


if __name__ == "__main__":
    main()
