#!/usr/bin/python3
"""swirl_sim --threads 2 gives the same run as one thread, to the last bit: trajectories.csv, events.csv and
summary.json are byte for byte the same, on scenes with every PRF kind (attractor, constant, harmonic with maps
that grow by sensing), both integrators, and kills and freezes."""
import argparse
import filecmp
import os
import subprocess
import sys


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--sim", required=True)
    p.add_argument("--scenario", required=True, help="swirl_scenario")
    p.add_argument("--root", required=True)
    p.add_argument("--work", required=True)
    a = p.parse_args()
    os.makedirs(a.work, exist_ok=True)
    failures = 0

    def check(ok, what):
        nonlocal failures
        print(("ok   " if ok else "FAIL ") + what)
        failures += not ok

    def generated(kind, agents, seed):
        path = os.path.join(a.work, f"{kind}-{agents}.yaml")
        subprocess.run([a.scenario, "generate", kind, "--agents", str(agents), "--seed", str(seed), "--out", path],
                       check=True, timeout=60)
        return path

    scenes = [
        ("swaps, 120 agents, two kills and a freeze", generated("swaps", 120, 3),
         ["--kill", "5@3", "--kill", "60@7.5", "--freeze", "17@2:4"]),
        ("lanes, 80 agents, a kill", generated("lanes", 80, 4), ["--kill", "11@2"]),
        ("rooms, harmonic maps grown by sensing", generated("rooms", 8, 5), ["--kill", "2@6"]),
        ("Case 3 in 3-D, RK4", os.path.join(a.root, "scenarios/paper/case3-swap-3d.yaml"), []),
    ]
    for name, scene, faults in scenes:
        runs = []
        for threads in (1, 2):
            out = os.path.join(a.work, f"{os.path.basename(scene)}-{threads}")
            proc = subprocess.run([a.sim, scene, "--out", out, "--quiet", "--threads", str(threads), *faults],
                                  capture_output=True, text=True, timeout=600)
            check(proc.returncode == 0, f"{name}, {threads} thread(s): swirl_sim exited 0 ({proc.returncode}) "
                                        f"{proc.stderr[-300:]}")
            runs.append(out)
        rows = os.path.getsize(os.path.join(runs[0], "trajectories.csv"))
        same = all(filecmp.cmp(os.path.join(runs[0], f), os.path.join(runs[1], f), shallow=False)
                   for f in ("trajectories.csv", "events.csv", "summary.json"))
        check(same and rows > 10000, f"{name}: 2 threads give the same files as 1 ({rows} bytes of rows)")
    print(f"threads: {failures} failed check(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
