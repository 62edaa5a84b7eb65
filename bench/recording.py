#!/usr/bin/python3
"""What recording costs: RVO2's Circle (bench/rvo2_circle.py's scene) run by swirl_sim with a row per agent at every
step, at every 10th step, and with no rows. Prints, for each, the median CPU time (user + system) over --repeat
runs, the size of trajectories.csv, and the ratio against the run with no rows, measured in the same run.

Usage: bench/recording.py [--agents 250] [--dt 0.05] [--repeat 3] [--bin build/world]
"""
import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rvo2_circle import scenario  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--agents", type=int, default=250)
    p.add_argument("--dt", type=float, default=0.05)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--bin", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build", "world"))
    a = p.parse_args()
    sim = os.path.join(a.bin, "swirl_sim")
    if not os.access(sim, os.X_OK):
        sys.exit(f"{sim}: not built (scripts/build)")
    with tempfile.TemporaryDirectory() as work:
        path = os.path.join(work, "circle.yaml")
        with open(path, "w") as f:
            f.write(scenario(a.agents, a.dt, True))
        results = {}
        for name, flags in [("no rows", ["--no-trajectories"]), ("every 10th step", ["--record-every", "10"]),
                            ("every step", ["--record-every", "1"])]:
            cpu, size = [], 0
            for _ in range(a.repeat):
                out = os.path.join(work, "run")
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                proc = subprocess.run([sim, path, "--out", out, "--quiet", *flags], capture_output=True, text=True)
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                if proc.returncode != 0:
                    sys.exit(f"swirl_sim failed: {proc.stderr}")
                cpu.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
                size = os.path.getsize(os.path.join(out, "trajectories.csv"))
                subprocess.run(["rm", "-rf", out], check=True)
            results[name] = (statistics.median(cpu), size)
        base = results["no rows"][0]
        print(f"RVO2's Circle, N = {a.agents}, dt = {a.dt}: median of {a.repeat} runs")
        print(f"{'recorded':>16} {'CPU s':>8} {'x no rows':>10} {'trajectories.csv':>18}")
        for name, (cpu, size) in results.items():
            print(f"{name:>16} {cpu:8.2f} {cpu / base:10.2f} {size / 1e6:15.1f} MB")


if __name__ == "__main__":
    main()
