#!/usr/bin/python3
"""What the second core buys: swirl_sim --threads 2 against --threads 1 on RVO2's Circle (bench/rvo2_circle.py's
scene, safety on, dt 0.25, no trajectory rows), for the first --seconds of simulated time (the crowded middle of
the run is where the controllers cost most; the whole scene at 10,000 agents takes minutes per run). Prints the
median wall time of --repeat runs each, and the speed-up. The two runs' summaries must be equal: the threads do not
change the run.

Usage: bench/threads.py [--agents 1000,10000] [--seconds 400] [--repeat 3] [--bin build/world]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rvo2_circle import scenario  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--agents", default="1000,10000")
    p.add_argument("--seconds", type=float, default=400.0, help="simulated time of each run [s]")
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--bin", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "world"))
    a = p.parse_args()
    sim = os.path.join(a.bin, "swirl_sim")
    print(f"{'N':>6} {'steps':>6} {'1 thread s':>11} {'2 threads s':>12} {'speed-up':>9}")
    with tempfile.TemporaryDirectory() as work:
        for n in [int(v) for v in a.agents.split(",")]:
            text = re.sub(r"duration: [0-9.e+]+", f"duration: {a.seconds}", scenario(n, 0.25, True), count=1)
            path = os.path.join(work, f"circle-{n}.yaml")
            with open(path, "w") as f:
                f.write(text)
            walls, summaries = {1: [], 2: []}, {}
            for _ in range(a.repeat):
                for threads in (1, 2):
                    out = os.path.join(work, f"run-{n}-{threads}")
                    began = time.monotonic()
                    proc = subprocess.run([sim, path, "--out", out, "--quiet", "--no-trajectories", "--threads",
                                           str(threads)], capture_output=True, text=True)
                    walls[threads].append(time.monotonic() - began)
                    if proc.returncode != 0:
                        sys.exit(f"swirl_sim failed: {proc.stderr[-500:]}")
                    with open(os.path.join(out, "summary.json")) as f:
                        summaries[threads] = json.load(f)
            if summaries[1] != summaries[2]:
                sys.exit(f"N = {n}: the runs with 1 and 2 threads differ")
            one, two = statistics.median(walls[1]), statistics.median(walls[2])
            print(f"{n:>6} {summaries[1]['steps']:>6} {one:>11.2f} {two:>12.2f} {one / two:>9.2f}", flush=True)


if __name__ == "__main__":
    main()
