#!/usr/bin/python3
"""swirl_report on real runs: its numbers agree with what the world model measured (summary.json) and with the
recording, on a clean run, a run with overlaps, a deadlocked run and a record cut off mid-line.

Usage: check_report.py --sim SWIRL_SIM --scenario SWIRL_SCENARIO --root SOURCE --work DIR
"""
import argparse
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "process"))
from harness import check, finish  # noqa: E402


def main():
    p = argparse.ArgumentParser()
    for a in ("--sim", "--scenario", "--root", "--work"):
        p.add_argument(a, required=True)
    args = p.parse_args()
    os.makedirs(args.work, exist_ok=True)
    report_bin = os.path.join(args.root, "scripts", "swirl_report")

    def simulate(scene, name):
        out = os.path.join(args.work, name)
        subprocess.run([args.sim, scene, "--out", out, "-q"], check=True, timeout=300)
        return out

    def report(run):
        proc = subprocess.run([report_bin, run], capture_output=True, text=True, timeout=300)
        print(proc.stdout[-1500:], proc.stderr[-500:])
        check(proc.returncode == 0, f"swirl_report {os.path.basename(run)} exited {proc.returncode}")
        with open(os.path.join(run, "report.json")) as f:
            return json.load(f), proc.stdout

    def summary(run):
        with open(os.path.join(run, "summary.json")) as f:
            return json.load(f)

    # Case 1: both arrive; the CRF acts only while they pass (docs/paper-results.md: zero from t = 2.79 s).
    run = simulate(os.path.join(args.root, "scenarios", "paper", "case1-swap.yaml"), "case1")
    r, text = report(run)
    s = summary(run)
    check(r["arrival_rate"] == 1.0 and r["fates"] == {"arrived": 2}, f"case 1: both arrived ({r['fates']})")
    check(r["makespan"] == max(a["arrival_time"] for a in s["agents"]), f"case 1: makespan {r['makespan']} s")
    check(abs(r["min_separation"] - s["min_separation"]) < 1e-9,
          f"case 1: the per-step minimum separation {r['min_separation']} equals the world's {s['min_separation']}")
    check([a["path_length"] for a in r["per_agent"]] == [a["path_length"] for a in s["agents"]],
          "case 1: the path lengths are the world's")
    with open(os.path.join(run, "min_separation.csv")) as f:
        rows = sum(1 for _ in f) - 1
    check(rows == s["steps"] + 1, f"case 1: one separation row per recorded step ({rows})")
    check(r["crf_last_active"] is not None and 2.0 < r["crf_last_active"] < 3.0,
          f"case 1: the CRF is last active at t = {r['crf_last_active']} s, as the paper's Fig. 14")
    check("arrival rate   2 of 2 (100 %)" in text and "makespan" in text, "case 1: the printed report")

    # A dense circle of 50 without the safety filter overlaps: the report counts what the world counted.
    scene = os.path.join(args.work, "circle-50.yaml")
    subprocess.run([args.scenario, "generate", "circle", "--agents", "50", "-o", scene], check=True, timeout=60)
    with open(scene) as f:
        text = f.read()
    with open(scene, "w") as f:
        f.write(text.replace("agent_defaults:\n", "agent_defaults:\n  safety: false\n", 1))
    run = simulate(scene, "circle-50")
    r, _ = report(run)
    s = summary(run)
    check(r["overlap_pair_steps"] == s["overlaps"] and s["overlaps"] > 0,
          f"circle 50: {r['overlap_pair_steps']} overlap pair-steps, the world counted {s['overlaps']}")
    check(abs(r["deepest_penetration"] + s["min_separation"]) < 1e-9,
          f"circle 50: deepest penetration {r['deepest_penetration']:.4f} m = -min separation")

    # Case 8 deadlocks in the tight passage: the report names the agents and the reason.
    run = simulate(os.path.join(args.root, "scenarios", "paper", "case8-tight-passage.yaml"), "case8")
    r, text = report(run)
    dead = [d["id"] for d in r["deadlocked"]]
    reasons = ("a cycle without progress", "a stable equilibrium", "a fixed point", "its goal is covered")
    check(dead and all(d["reason"].startswith(reasons) for d in r["deadlocked"]),
          f"case 8: deadlocked agents {dead} with their reason")
    check(r["makespan"] is None and r["arrival_rate"] < 1.0, "case 8: no makespan when not everyone arrived")

    # A record cut off in the middle of a line (a world killed with SIGKILL): the complete steps are reported.
    cut = os.path.join(args.work, "cut")
    shutil.rmtree(cut, ignore_errors=True)
    shutil.copytree(os.path.join(args.work, "case1"), cut)
    path = os.path.join(cut, "trajectories.csv")
    with open(path, "rb") as f:
        data = f.read()
    with open(path, "wb") as f:
        f.write(data[: len(data) // 2 + 7])
    r, _ = report(cut)
    check(0 < r["steps"] < summary(cut)["steps"], f"a cut record: {r['steps']} complete steps reported")

    proc = subprocess.run([report_bin, os.path.join(args.work, "nowhere")], capture_output=True, text=True)
    check(proc.returncode == 2 and "nowhere" in proc.stderr and "summary.json" in proc.stderr,
          f"not a run directory: exit {proc.returncode}, '{proc.stderr.strip()}'")
    finish("report.metrics")


if __name__ == "__main__":
    main()
