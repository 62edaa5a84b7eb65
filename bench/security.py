#!/usr/bin/python3
"""The cost of DDS Security: Case 5 in lockstep through scripts/launch, plain and secure (--secure), alternating,
each run's median step wall time from the world's --step-times. Prints the medians of the runs and the secure to
plain ratio, both measured in the same invocation (docs/security.md, "Cost"). Not a timed test.

Usage: bench/security.py [--runs 3] [--bin build] [--domain 93]
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "scenarios", "paper", "case5-lanes.yaml")


def median_step_us(bin_dir, domain, work, secure):
    """One run; the median of its step wall times [us], and its step count."""
    out = os.path.join(work, "secure" if secure else "plain")
    times = os.path.join(work, "steps.csv")
    cmd = [sys.executable, os.path.join(ROOT, "scripts", "launch"), SCENE, "--out", out, "--bin", bin_dir,
           "--domain", str(domain), "--quiet", f"--world-arg=--step-times={times}"]
    if secure:
        cmd += ["--secure", os.path.join(work, "sec")]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    if proc.returncode != 0:
        sys.exit(f"security: the {'secure' if secure else 'plain'} run failed ({proc.returncode}):\n{proc.stdout[-800:]}")
    with open(times) as f:
        steps = [float(line.split(",")[1]) for line in f if "," in line]
    return 1e6 * statistics.median(steps), len(steps)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--runs", type=int, default=3)
    p.add_argument("--bin", default=os.path.join(ROOT, "build"))
    p.add_argument("--domain", type=int, default=93)
    args = p.parse_args()
    if args.runs < 1:
        sys.exit("security: --runs must be >= 1")
    with tempfile.TemporaryDirectory(prefix="swirl-security-") as work:
        subprocess.run([os.path.join(ROOT, "scripts", "make-security"), os.path.join(work, "sec"), "1-8"], check=True,
                       capture_output=True, timeout=120)
        runs = {False: [], True: []}
        for _ in range(args.runs):  # alternating, so that a busier moment weighs on both modes
            for secure in (False, True):
                us, steps = median_step_us(args.bin, args.domain, work, secure)
                runs[secure].append(us)
    plain, secure = statistics.median(runs[False]), statistics.median(runs[True])
    print(f"security: Case 5 in lockstep, 8 agents, {steps} steps, {args.runs} runs each")
    print("  mode     median step [us] (runs)                steps/s   ratio")
    for name, values, m in (("plain", runs[False], plain), ("secure", runs[True], secure)):
        print(f"  {name:7s}  {m:8.0f} ({', '.join(f'{v:.0f}' for v in values):28s})  {1e6 / m:7.0f}   {m / plain:5.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
