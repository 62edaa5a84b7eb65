#!/usr/bin/python3
"""RVO2's Circle benchmark generalised to N agents, run with swirl_sim.

A circle of radius 0.8 N m, discs of radius 1.5 m, each bound for the antipodal point, preferred speed 1 m/s
(the attractor PRF saturated at 1 m/s), delta 1 m so that the target zones meet no one (eq. 3), Euler.
Prints, for each N and dt, the CPU time, the steps, the makespan, the minimum separation and the overlap
pair-steps, with the safety filter on and (with --compare-off) off; and, where RVO2's figures are known, the
CPU time as a multiple of RVO2's for the whole scene and RVO2's makespan. RVO2 is not packaged by Debian, so it is
not run here: its figures are its own doStep time, measured on this machine class (single-threaded, RVO2's Circle
defaults, dt 0.25).

Usage: bench/rvo2_circle.py [--agents 250,1000] [--dt 0.05,0.25] [--compare-off | --off-only] [--bin build/world]
"""
import argparse
import json
import math
import os
import resource
import subprocess
import sys
import tempfile


# RVO2 on the same scene at dt 0.25: N -> (CPU for the whole scene [s], makespan [s]).
RVO2 = {250: (0.44, 860.0), 1000: (6.46, 2837.0), 5000: (120.0, 10114.0)}


def scenario(n, dt, safety):
    r = 0.8 * n
    half = r + 10.0
    lines = [
        f"# RVO2's Circle with {n} agents (bench/rvo2_circle.py)",
        f"name: rvo2-circle-{n}",
        "dimension: 2",
        f"workspace: {{min: [{-half}, {-half}], max: [{half}, {half}]}}",
        f"run: {{dt: {dt}, duration: {max(200.0, 12.0 * r)}, integrator: euler, arrival_tolerance: 0.05,"
        " deadlock_window: 1.0e9}",
        "agent_defaults: {radius: 1.5, delta: 1, crf: {kr: 2, kt: 1},"
        f" prf: {{kind: attractor, kg: 0.4, max_speed: 1}}, safety: {'true' if safety else 'false'}}}",
        "agents:",
    ]
    for k in range(n):
        a = 2.0 * math.pi * k / n
        x, y = r * math.cos(a), r * math.sin(a)
        lines.append(f"  - {{id: {k}, start: [{x:.9f}, {y:.9f}], goal: [{-x:.9f}, {-y:.9f}]}}")
    return "\n".join(lines) + "\n"


def run(sim, n, dt, safety, work):
    path = os.path.join(work, f"circle-{n}-{dt}-{int(safety)}.yaml")
    with open(path, "w") as f:
        f.write(scenario(n, dt, safety))
    out = os.path.join(work, f"run-{n}-{dt}-{int(safety)}")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = subprocess.run([sim, path, "--out", out, "--quiet", "--no-trajectories"], capture_output=True, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        sys.exit(f"swirl_sim failed on {path}: {proc.stderr}")
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    arrived = [a for a in s["agents"] if a["status"] == "arrived"]
    makespan = max((a["arrival_time"] for a in arrived), default=float("nan"))
    return {"n": n, "dt": dt, "safety": safety, "cpu_s": (after.ru_utime - before.ru_utime),
            "steps": s["steps"], "arrived": len(arrived), "makespan_s": makespan,
            "min_separation_m": s["min_separation"], "overlaps": s["overlaps"]}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--agents", default="250,1000")
    p.add_argument("--dt", default="0.05,0.25")
    which = p.add_mutually_exclusive_group()
    which.add_argument("--compare-off", action="store_true", help="also run each scene with the safety filter off")
    which.add_argument("--off-only", action="store_true", help="run each scene with the safety filter off only")
    p.add_argument("--bin", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "world"))
    p.add_argument("--json", help="also write the rows here")
    a = p.parse_args()
    sim = os.path.join(a.bin, "swirl_sim")
    safeties = [True, False] if a.compare_off else [False] if a.off_only else [True]
    rows = []
    print(f"{'N':>6} {'dt':>5} {'safety':>6} {'CPU s':>8} {'steps':>7} {'arrived':>8} {'makespan s':>10} "
          f"{'min sep m':>10} {'overlaps':>9} {'x RVO2 CPU':>10} {'RVO2 makespan':>13}", flush=True)
    with tempfile.TemporaryDirectory() as work:
        for n in [int(v) for v in a.agents.split(",")]:
            for dt in [float(v) for v in a.dt.split(",")]:
                for safety in safeties:
                    r = run(sim, n, dt, safety, work)
                    rvo2_cpu, rvo2_makespan = RVO2.get(n, (float("nan"), float("nan")))
                    r["cpu_over_rvo2"] = r["cpu_s"] / rvo2_cpu
                    rows.append(r)
                    print(f"{n:>6} {dt:>5} {'on' if safety else 'off':>6} {r['cpu_s']:>8.2f} {r['steps']:>7} "
                          f"{r['arrived']:>5}/{n:<3}{'':>0} {r['makespan_s']:>9.1f} {r['min_separation_m']:>10.4f} "
                          f"{r['overlaps']:>9} {r['cpu_over_rvo2']:>10.2f} {rvo2_makespan:>13.0f}", flush=True)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
