#!/usr/bin/python3
"""One lockstep step with N agent processes, against a raw Fast DDS round trip measured in the same run.

Prints the median and p99 of both, and their ratio (the goal in docs/performance.md: a step within 4 round trips).
Then the CPU a step costs, world and agents, read from /proc over 6 s of a longer run: on two cores a step
cannot take less than half of it, which it prints in round trips too.
Usage: bench/lockstep_step.py [--agents 10] [--bin build] [--domain 90]
"""
import argparse
import math
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from swirl_tools import procs  # noqa: E402


def circle(n, path, least_radius=8.0, duration=60):
    r = max(least_radius, 5.0 * n / (2 * math.pi) * 1.1)
    lines = [f"name: bench-circle-{n}", "dimension: 2",
             f"workspace: {{min: [{-r - 3}, {-r - 3}], max: [{r + 3}, {r + 3}]}}",
             f"run: {{dt: 0.01, duration: {duration}, integrator: euler}}", "agents:"]
    for i in range(n):
        a = 2 * math.pi * i / n
        x, y = r * math.cos(a), r * math.sin(a)
        lines.append(f"  - {{id: {i}, start: [{x:.6f}, {y:.6f}], goal: [{-x:.6f}, {-y:.6f}]}}")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def cpu_per_step(bin_dir, domain, n, work, window=6.0):
    """The launcher's run of a circle of at least 100 m radius (10,000 steps or more), measured over `window`
    seconds of stepping: (steps, world CPU per step, each agent's CPU per step) [s]. The world's step-times file is
    written in blocks of about 200 lines, so the step count is good to about 200."""
    scenario = os.path.join(work, "long.yaml")
    circle(n, scenario, least_radius=100.0, duration=600)
    times = os.path.join(work, "long-steps.csv")

    def steps():
        if not os.path.exists(times):
            return 0
        with open(times) as f:
            return sum(1 for _ in f)

    launcher = subprocess.Popen([sys.executable, os.path.join(ROOT, "scripts", "launch"), scenario, "--out",
                                 os.path.join(work, "long"), "--domain", str(domain), "--bin", bin_dir, "--quiet",
                                 f"--world-arg=--step-times={times}"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 60
        while steps() < 500 and time.time() < deadline and launcher.poll() is None:
            time.sleep(0.1)
        running = procs.processes(domain, names=procs.SWIRL_PROGRAMS)
        s0, c0 = steps(), [procs.cpu_seconds(pid) for pid, _ in running]
        time.sleep(window)
        s1, c1 = steps(), [procs.cpu_seconds(pid) for pid, _ in running]
        names = [name for _, name in running]
        if (launcher.poll() is not None or None in c1 or names.count("swirl_world") != 1
                or names.count("swirl_agent") != n or s0 < 500 or s1 - s0 < 1000):
            sys.exit(f"the long run did not step steadily: {names.count('swirl_agent')} agents, {s0} steps before "
                     f"the window, {s1 - s0} in it")
    finally:
        launcher.send_signal(signal.SIGINT)  # the launcher stops its processes and leaves nothing behind
        try:
            launcher.wait(timeout=30)
        except subprocess.TimeoutExpired:
            launcher.kill()
            launcher.wait()
    per_step = {name: [] for name in names}
    for name, a, b in zip(names, c0, c1):
        per_step[name].append((b - a) / (s1 - s0))
    return s1 - s0, per_step["swirl_world"][0], per_step["swirl_agent"]


def pingpong(bin_dir, domain, count):
    exe = os.path.join(bin_dir, "bench", "swirl_pingpong")
    pong = subprocess.Popen([exe, "--role", "pong", "--domain", str(domain)])
    try:
        out = subprocess.run([exe, "--role", "ping", "--domain", str(domain), "--count", str(count)],
                             capture_output=True, text=True, timeout=120, check=True).stdout
    finally:
        try:
            pong.wait(timeout=2)
        except subprocess.TimeoutExpired:
            pong.kill()
            pong.wait()
    return [float(v) / 1e6 for v in out.split()]


def quantile(values, q):
    s = sorted(values)
    return s[min(len(s) - 1, int(q * len(s)))]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--agents", type=int, default=10)
    p.add_argument("--bin", default=os.path.join(ROOT, "build"))
    p.add_argument("--domain", type=int, default=90)
    p.add_argument("--count", type=int, default=2000)
    args = p.parse_args()
    work = tempfile.mkdtemp(prefix="swirl-bench-")
    scenario = os.path.join(work, "circle.yaml")
    circle(args.agents, scenario)

    trips = pingpong(args.bin, args.domain, args.count)
    times = os.path.join(work, "steps.csv")
    subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "launch"), scenario, "--out", os.path.join(work, "run"),
                    "--domain", str(args.domain), "--bin", args.bin, "--quiet", f"--world-arg=--step-times={times}"],
                   check=True, capture_output=True, timeout=600)
    trips += pingpong(args.bin, args.domain, args.count)
    with open(times) as f:
        steps = [float(line.split(",")[1]) for line in f if line.strip()][50:]  # past the start-up
    step_med, trip_med = statistics.median(steps), statistics.median(trips)
    print(f"lockstep step, {args.agents} agent processes: median {step_med * 1e6:.0f} us, "
          f"p99 {quantile(steps, 0.99) * 1e6:.0f} us over {len(steps)} steps ({1 / step_med:.0f} steps/s)")
    print(f"raw Fast DDS round trip (same node, QoS and types): median {trip_med * 1e6:.0f} us, "
          f"p99 {quantile(trips, 0.99) * 1e6:.0f} us over {len(trips)} trips")
    print(f"ratio step / round trip (medians): {step_med / trip_med:.2f}  (goal: <= 4)")
    done, world_cpu, agent_cpu = cpu_per_step(args.bin, args.domain, args.agents, work)
    total = world_cpu + sum(agent_cpu)
    print(f"CPU per step over {done} steps of a longer run: world {world_cpu * 1e6:.0f} us, each agent "
          f"{statistics.median(agent_cpu) * 1e6:.0f} us (median), all {total * 1e6:.0f} us; on two cores a step takes at "
          f"least {total / 2 * 1e6:.0f} us, {total / 2 / trip_med:.2f} round trips")


if __name__ == "__main__":
    main()
