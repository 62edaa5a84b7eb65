"""scripts/soak [--seconds 300]: a realtime run with agents joining and leaving all the time (docs/reliability.md).

Two slow anchor agents keep the run open. The run fills up to --alive agents (50), then every 3 s two new
agents join on a circle, bound across the centre, one older agent leaves (SIGTERM) and another is killed
(SIGKILL; `--failed remove`). It samples the world's RSS every 5 s and reads each step's wall time. It
prints and writes `soak.json`, then checks six things:
  - the run completes (launcher exit 0);
  - the world's RSS grows by at most --rss-growth MiB between the end of the first minute (or third of the run,
    if shorter) and the end;
  - no swirl process of the soak's DDS domain is left afterwards;
  - about --alive agent processes were alive at once, and the realtime loop kept pace (every 30 s window's step
    p99 within two periods);
  - no disc was pressed into another deeper than --max-overlap (0.1 m).
It discovers through a Fast DDS Discovery Server that the launcher starts (--simple-discovery: multicast).
Exit status 0 when all hold, 1 otherwise, 2 for a bad command line.
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import threading
import time

from swirl_tools.procs import SWIRL_PROGRAMS, processes, rss_mib

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DT = 0.05  # the soak scene's step [s]


def parse_args():
    p = argparse.ArgumentParser(prog="soak", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--seconds", type=float, default=300.0, help="length of the churn [s] (default 300)")
    p.add_argument("--domain", type=int, default=int(os.environ.get("SWIRL_DOMAIN", "61")))
    p.add_argument("--out", default=os.path.join(ROOT, "runs", "soak"))
    p.add_argument("--bin", default=os.environ.get("SWIRL_BIN", os.path.join(ROOT, "build")))
    p.add_argument("--alive", type=int, default=50, help="agents alive at a time, anchors included (default 50)")
    p.add_argument("--simple-discovery", action="store_true",
                   help="multicast discovery instead of a Fast DDS Discovery Server started for the soak "
                        "(docs/deployment.md); it does not keep up with 50 agent processes on two cores")
    p.add_argument("--rss-growth", type=float, default=20.0, help="largest allowed RSS growth after the first minute [MiB]")
    p.add_argument("--max-overlap", type=float, default=0.1,
                   help="deepest allowed overlap of two discs [m] (default 0.1: two bodies closing at the purpose "
                        "field's 1 m/s for one 0.05 s step; the contact guard stops any pressing beyond)")
    args = p.parse_args()
    problem = None
    if not args.seconds >= 30:
        problem = f"--seconds {args.seconds}: must be >= 30"
    elif not args.max_overlap >= 0:
        problem = f"--max-overlap {args.max_overlap}: must be >= 0"
    elif not 4 <= args.alive <= 200:
        problem = f"--alive {args.alive}: must be in [4, 200]"
    elif swirl_processes(args.domain):
        problem = f"swirl processes already run on domain {args.domain}"
    return args, problem


def swirl_processes(domain):
    return processes(domain, SWIRL_PROGRAMS)


def write_scene(args):
    scene = os.path.join(args.out, "soak-scene.yaml")
    with open(scene, "w") as f:
        f.write(f"""# scripts/soak: two slow anchors keep the run open while agents come and go.
name: soak
dimension: 2
workspace: {{min: [-30, -30], max: [30, 30]}}
run: {{dt: {DT}, duration: {args.seconds + 15}, deadlock_window: 30}}
agent_defaults: {{radius: 0.5, delta: 0.8}}
agents:
  - {{id: 1, start: [-29, 29], goal: [29, 29], prf: {{kind: constant, velocity: [0.01, 0]}}}}
  - {{id: 2, start: [-29, -29], goal: [29, -29], prf: {{kind: constant, velocity: [0.01, 0]}}}}
""")
    return scene


def churn(args, radius=27.0):
    """The launcher's --add, --leave and --kill values. 60 places on a circle, used in turn; each agent is bound for
    the point across the centre on a smaller circle, so that arrived agents do not sit where new ones start. First
    the run fills up to --alive agents (four a second); then every 3 s two join, one of the oldest leaves and another
    is killed."""
    places = [(radius * math.cos(2 * math.pi * k / 60), radius * math.sin(2 * math.pi * k / 60)) for k in range(60)]
    adds, leaves, kills, alive = [], [], [], []
    state = {"next_id": 100, "place": 0}

    def join(t):
        x, y = places[state["place"] % 60]
        state["place"] += 7  # spread the arrivals around the circle
        adds.append(f"{state['next_id']}:{x:.3f},{y:.3f}:{-0.6 * x:.3f},{-0.6 * y:.3f}@{t:.2f}")
        alive.append((state["next_id"], t))
        state["next_id"] += 1

    t = 1.0
    while len(alive) < args.alive - 2:
        for _ in range(min(4, args.alive - 2 - len(alive))):
            join(t)
        t += 1.0
    while t < args.seconds - 5:
        join(t)
        join(t)
        old = [a for a in alive if a[1] <= t - 20]
        if len(old) >= 2:
            leaves.append(f"{old[0][0]}@{t + 1.5:.2f}")
            kills.append(f"{old[1][0]}@{t + 1.5:.2f}")
            alive = [a for a in alive if a[0] not in (old[0][0], old[1][0])]
        t += 3.0
    return adds, leaves, kills


def launch_and_sample(args, cmd):
    """Runs the launcher; every 5 s samples (wall seconds since start, world RSS MiB, agent processes). Returns the
    launcher's exit status, its output lines, the samples and the processes left afterwards."""
    samples = []
    began = time.monotonic()
    launcher = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    output = []
    reader = threading.Thread(target=lambda: output.extend(launcher.stdout), daemon=True)
    reader.start()
    while launcher.poll() is None:
        procs = swirl_processes(args.domain)
        world = [pid for pid, name in procs if name == "swirl_world"]
        if world:
            rss = rss_mib(world[0])
            if rss is not None:
                samples.append((time.monotonic() - began, rss, sum(1 for _, n in procs if n == "swirl_agent")))
        time.sleep(5.0)
    reader.join(timeout=10)
    time.sleep(1.0)
    return launcher.returncode, output, samples, swirl_processes(args.domain)


def step_windows(step_times):
    """Step wall times (realtime: each is one period of DT) in 30 s windows: median, p99 and max [ms]."""
    periods = []
    if os.path.exists(step_times):
        with open(step_times) as f:
            periods = [float(line.split(",")[1]) for line in f if "," in line]
    windows = []
    per_window = int(30 / DT)
    for k in range(0, len(periods), per_window):
        w = sorted(periods[k:k + per_window])
        if len(w) > 10:
            windows.append({"from_s": k * DT, "median_ms": 1e3 * statistics.median(w),
                            "p99_ms": 1e3 * w[int(0.99 * (len(w) - 1))], "max_ms": 1e3 * w[-1]})
    return windows


def print_tables(output, samples, windows):
    print("".join(output[-6:]), end="")
    print("  t [s]   world RSS [MiB]   agent processes")
    for s, r, n in samples[:: max(1, len(samples) // 12)]:
        print(f"  {s:6.0f}   {r:15.1f}   {n:15d}")
    print("  window [s]   step median [ms]   p99 [ms]   max [ms]   (target {:.0f} ms)".format(1e3 * DT))
    for w in windows:
        print(f"  {w['from_s']:10.0f}   {w['median_ms']:16.2f}   {w['p99_ms']:8.2f}   {w['max_ms']:8.2f}")


def judge(args, result, samples, warm_up):
    """Prints each of the six checks; True when all hold."""
    ok = True

    def check(condition, message):
        nonlocal ok
        print(("ok   " if condition else "FAIL ") + message)
        ok &= bool(condition)

    growth, windows = result["rss_growth_after_first_minute_mib"], result["step_period_windows"]
    check(result["launcher_exit"] == 0, f"the run completed (launcher exit {result['launcher_exit']}); "
          f"fates {result['fates']}")
    check(growth is not None and growth <= args.rss_growth,
          f"the world's RSS grew {growth if growth is None else round(growth, 1)} MiB after the first minute "
          f"(bound {args.rss_growth} MiB)")
    check(not result["leaked_processes"], f"no process left behind ({result['leaked_processes']})")
    busy = sorted(n for s_, _, n in samples if s_ >= warm_up)
    check(busy and busy[len(busy) // 2] >= args.alive,
          f"at least --alive {args.alive} agents were alive at once: a median of {busy[len(busy) // 2] if busy else 0} "
          f"agent processes after the first minute (the 2 anchors included)")
    worst_p99 = max((w["p99_ms"] for w in windows), default=math.inf)
    check(worst_p99 <= 2e3 * DT, f"the realtime loop kept pace: the worst 30 s window's step p99 is {worst_p99:.1f} ms "
          f"(bound: two periods, {2e3 * DT:.0f} ms)")
    separation = result["min_separation"]
    check(separation is not None and -separation <= args.max_overlap,
          f"no disc pressed into another: the deepest overlap is {0.0 if separation is None else max(0.0, -separation):.3f} m "
          f"in {result['overlaps']} pair-steps (bound {args.max_overlap} m)")
    return ok


def main():
    args, problem = parse_args()
    if problem:
        print(f"soak: error: {problem}", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    scene = write_scene(args)
    adds, leaves, kills = churn(args)
    step_times = os.path.join(args.out, "step_times.csv")
    cmd = [sys.executable, os.path.join(ROOT, "scripts", "launch"), scene, "--out", args.out, "--bin", args.bin,
           "--domain", str(args.domain), "--quiet", "--timeout", str(args.seconds + 120),
           "--world-arg=--mode=realtime", "--world-arg=--failed=remove", f"--world-arg=--step-times={step_times}",
           # 51 processes on two cores: a 3 s lease (on both sides: the QoS must match) keeps a starved agent
           # from being taken for dead
           "--world-arg=--liveliness=3", "--agent-arg=--liveliness=3"]
    if not args.simple_discovery:
        cmd.append("--discovery-server")
    cmd += [f"--add={a}" for a in adds] + [f"--leave={a}" for a in leaves] + [f"--kill={a}" for a in kills]
    print(f"soak: {args.seconds:.0f} s, {len(adds)} joins, {len(leaves)} leaves, {len(kills)} kills, domain {args.domain}",
          flush=True)
    returncode, output, samples, leaked = launch_and_sample(args, cmd)
    windows = step_windows(step_times)
    warm_up = min(60.0, args.seconds / 3)  # discovery and the first joins settle
    after_minute = [r for s, r, _ in samples if s >= warm_up]
    summary = {}
    if os.path.exists(os.path.join(args.out, "summary.json")):
        with open(os.path.join(args.out, "summary.json")) as f:
            summary = json.load(f)
    fates = {}
    for a in summary.get("agents", []):
        fates[a["status"]] = fates.get(a["status"], 0) + 1
    result = {
        "seconds": args.seconds, "joins": len(adds), "leaves": len(leaves), "kills": len(kills),
        "launcher_exit": returncode, "fates": fates,
        "rss_mib": [{"t_s": round(s, 1), "rss": round(r, 1), "agent_processes": n} for s, r, n in samples],
        "rss_growth_after_first_minute_mib": after_minute[-1] - after_minute[0] if len(after_minute) >= 2 else None,
        "rss_growth_bound_mib": args.rss_growth,
        "step_period_target_ms": 1e3 * DT, "step_period_windows": windows,
        "leaked_processes": [f"{name} {pid}" for pid, name in leaked],
        "min_separation": summary.get("min_separation"), "overlaps": summary.get("overlaps"),
    }
    with open(os.path.join(args.out, "soak.json"), "w") as f:
        json.dump(result, f, indent=1)
    print_tables(output, samples, windows)
    ok = judge(args, result, samples, warm_up)
    print(f"wrote {os.path.join(args.out, 'soak.json')}")
    return 0 if ok else 1
