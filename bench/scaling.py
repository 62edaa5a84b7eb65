#!/usr/bin/python3
"""The distributed scaling runs: lockstep with 10, 50 and 100 agent processes (simple discovery, and the Fast DDS
Discovery Server), joining time, agent RSS, and host mode (1,000 agents in 4 processes), against a raw Fast DDS
round trip measured in the same run.

Each run is a circle scene stepped for a fixed number of steps. For each it prints: how long until every agent
was admitted and the first step went out (joining), the median and p99 step, steps/s, agents taken for dead, and
the median RSS of the agent processes.

Usage: bench/scaling.py [--bin build] [--domain 91] [--quick] [--slow]
  --quick: 10 and 50 processes only; --slow: also 100 processes with simple discovery (several minutes)
"""
import argparse
import math
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path[:0] = [os.path.join(ROOT, "bench"), os.path.join(ROOT, "scripts")]
from lockstep_step import pingpong, quantile  # noqa: E402
from swirl_tools import procs  # noqa: E402


def circle(n, steps, dt, path):
    r = max(8.0, 2.6 * n / (2 * math.pi))
    lines = [f"name: scaling-circle-{n}", "dimension: 2",
             f"workspace: {{min: [{-r - 3}, {-r - 3}], max: [{r + 3}, {r + 3}]}}",
             f"run: {{dt: {dt}, duration: {steps * dt:.6f}, integrator: euler}}",
             "agent_defaults: {radius: 0.5, delta: 0.8}", "agents:"]
    for i in range(1, n + 1):
        a = 2 * math.pi * i / n
        x, y = r * math.cos(a), r * math.sin(a)
        lines.append(f"  - {{id: {i}, start: [{x:.6f}, {y:.6f}], goal: [{-x:.6f}, {-y:.6f}]}}")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def agent_rss_mib(domain):
    """The RSS of every swirl_agent process on this domain [MiB]."""
    rss = (procs.rss_mib(pid) for pid, name in procs.processes(domain) if name == "swirl_agent")
    return [r for r in rss if r is not None]


def cpu_seconds(domain):
    """CPU time [s] used so far by the agent processes, the world and the Discovery Server of this run."""
    used = {"swirl_agent": 0.0, "swirl_world": 0.0, "fast-discovery-server": 0.0}
    for pid, name in procs.processes(domain):
        used[name] += procs.cpu_seconds(pid) or 0.0
    return used


def run(bin_dir, domain, n, label, launch_args, steps=300, dt=0.01, lease=3.0):
    if ONLY and ONLY not in label:
        return
    work = tempfile.mkdtemp(prefix=f"swirl-scaling-{n}-")
    scenario = os.path.join(work, "circle.yaml")
    circle(n, steps, dt, scenario)
    times = os.path.join(work, "steps.csv")
    out = os.path.join(work, "run")
    cmd = [sys.executable, os.path.join(ROOT, "scripts", "launch"), scenario, "--out", out, "--domain", str(domain),
           "--bin", bin_dir, "--quiet", f"--world-arg=--step-times={times}", f"--world-arg=--liveliness={lease}",
           "--world-arg=--start-timeout=120", f"--agent-arg=--liveliness={lease}", "--agent-arg=-q", *launch_args]
    began = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    joined, rss, cpu = None, [], None
    world_log = os.path.join(out, "logs", "world.log")
    while proc.poll() is None:
        # Joined when the world says it is stepping (it flushes that line; the step-times file is buffered).
        if joined is None and os.path.exists(world_log):
            with open(world_log) as f:
                if "; stepping" in f.read():
                    joined = time.monotonic() - began
                    cpu = cpu_seconds(domain)
        if joined is not None and not rss and os.path.exists(times) and os.path.getsize(times) > 2000:
            rss = agent_rss_mib(domain)
        time.sleep(0.05)
    proc.stdout.read()
    steps_s = []
    if os.path.exists(times):
        with open(times) as f:
            steps_s = [float(line.split(",")[1]) for line in f if line.strip()][20:]
    failed, lapsed = 0, 0
    ev = os.path.join(out, "events.csv")
    if os.path.exists(ev):
        with open(ev) as f:
            lines = f.readlines()
        failed = sum(1 for line in lines if ",fail," in line)
        lapsed = sum(1 for line in lines if ",lapse," in line)  # leases that ran out before a first answer
    if not steps_s:
        print(f"{label:<44} no steps recorded")
        return
    med = statistics.median(steps_s)
    print(f"{label:<44} join {joined:6.1f} s  step median {med * 1e3:7.2f} ms  p99 {quantile(steps_s, 0.99) * 1e3:8.2f} ms"
          f"  {1 / med:6.0f} steps/s  taken for dead {failed:3d} (lapsed {lapsed})  agent RSS median "
          f"{statistics.median(rss) if rss else float('nan'):5.1f} MiB", flush=True)
    if cpu and n >= 50:  # where joining's time goes: two cores give 2 CPU-seconds a second
        print(f"{'':<44} CPU used by then: agents {cpu['swirl_agent']:.2f} s, world {cpu['swirl_world']:.2f} s, "
              f"Discovery Server {cpu['fast-discovery-server']:.2f} s", flush=True)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--bin", default=os.path.join(ROOT, "build"))
    p.add_argument("--domain", type=int, default=91)
    p.add_argument("--quick", action="store_true")
    p.add_argument("--only", help="run only the runs whose label contains this text")
    p.add_argument("--slow", action="store_true",
                   help="also 100 processes with simple discovery (minutes: it is what the Discovery Server fixes)")
    args = p.parse_args()
    global ONLY
    ONLY = args.only
    trips = pingpong(args.bin, args.domain, 2000)
    trip = statistics.median(trips)
    print(f"raw Fast DDS round trip: median {trip * 1e6:.0f} us, p99 {quantile(trips, 0.99) * 1e6:.0f} us")
    # One agent: a lockstep step is one sensing-to-command round through the world, the latency to compare with
    # the raw round trip.
    run(args.bin, args.domain, 1, "1 agent process (sensing-to-command)", [], steps=2000)
    sizes = (10, 50) if args.quick else (10, 50, 100)
    for n in sizes:
        if n < 100 or args.slow:
            run(args.bin, args.domain, n, f"{n} agent processes, simple discovery", [])
        run(args.bin, args.domain, n, f"{n} agent processes, Discovery Server", ["--discovery-server"])
    if not args.quick:
        run(args.bin, args.domain, 100, "100 agent processes, Discovery Server, 25/s", ["--discovery-server",
                                                                                       "--pace", "25"])
        run(args.bin, args.domain, 1000, "1000 agents in 4 host processes", ["--hosts", "4"], steps=200, dt=0.05)
    trips = pingpong(args.bin, args.domain, 2000)
    print(f"raw Fast DDS round trip after: median {statistics.median(trips) * 1e6:.0f} us")


if __name__ == "__main__":
    main()
