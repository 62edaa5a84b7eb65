#!/usr/bin/python3
"""Runs a scenario in-process again and again, each time with one agent killed at a seeded random time, and counts
the survivors that arrive. Prints the schedules where some did not, with where they stopped.

Usage: scripts/kill_sweep.py SCENARIO [--runs 40] [--seed 1] [--until 16] [--duration S] [--bin build/world]
                             [--json FILE]
Each run is `swirl_sim SCENARIO --kill ID@T` with ID drawn from the scenario's agents and T uniform in [0, until]
(and `--duration S` when given: a survivor slowed by the dead body may need longer than the scenario's run).
Exit status: 0, or 1 when any run overlapped.
"""
import argparse
import json
import os
import random
import re
import subprocess
import sys
import tempfile


def agent_ids(path):
    """The ids under `agents:`, by a text scan for `id: N` (as swirl's scenarios and generators write them)."""
    with open(path) as f:
        text = f.read()
    return sorted({int(m) for m in re.findall(r"\bid:\s*(\d+)", text.split("agents:", 1)[1])})


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenario")
    p.add_argument("--runs", type=int, default=40)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--until", type=float, default=16.0, help="latest kill time [s]")
    p.add_argument("--duration", type=float, help="run each schedule this long instead of run.duration [s]")
    p.add_argument("--bin", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "world"))
    p.add_argument("--json", help="also write every run here: victim, time, fates and overlaps")
    a = p.parse_args()
    runs = []
    rng = random.Random(a.seed)
    ids = agent_ids(a.scenario)
    survivors = arrived = overlapped = 0
    longer = ["--duration", str(a.duration)] if a.duration else []
    with tempfile.TemporaryDirectory() as work:
        for k in range(a.runs):
            victim, t = rng.choice(ids), round(rng.uniform(0.0, a.until), 3)
            out = os.path.join(work, str(k))
            subprocess.run([os.path.join(a.bin, "swirl_sim"), a.scenario, "-o", out, "--kill", f"{victim}@{t}", "-q",
                            "--no-trajectories"] + longer, check=True)
            with open(os.path.join(out, "summary.json")) as f:
                s = json.load(f)
            others = [g for g in s["agents"] if g["id"] != victim]
            stuck = [(g["id"], g["status"], [round(v, 2) for v in g["final_position"][:2]]) for g in others
                     if g["status"] != "arrived"]
            survivors += len(others)
            arrived += len(others) - len(stuck)
            bad = s["overlaps"] + s["obstacle_overlaps"]
            overlapped += bad > 0
            runs.append({"victim": victim, "time": t, "fates": {str(g["id"]): g["status"] for g in s["agents"]},
                         "overlaps": s["overlaps"], "obstacle_overlaps": s["obstacle_overlaps"]})
            if stuck or bad:
                dead = [g for g in s["agents"] if g["id"] == victim][0]
                print(f"kill {victim}@{t}, dead at {[round(v, 2) for v in dead['final_position'][:2]]}: "
                      f"not arrived {stuck}; overlaps {s['overlaps']}, obstacle {s['obstacle_overlaps']}")
    print(f"{arrived} of {survivors} survivors arrived in {a.runs} runs; {overlapped} runs overlapped")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"survivors": survivors, "arrived": arrived, "runs": runs}, f, indent=1)
    return 1 if overlapped else 0


if __name__ == "__main__":
    sys.exit(main())
