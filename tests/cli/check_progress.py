#!/usr/bin/python3
"""Progress on a terminal: swirl_sim keeps one line up to date on a terminal (a pseudo-terminal here), with the
simulation time and the counts; through a pipe it prints no progress at all.

Usage: check_progress.py --sim SWIRL_SIM --scenario SWIRL_SCENARIO --work DIR
"""
import argparse
import os
import pty
import re
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "process"))
from harness import check, finish  # noqa: E402


def main():
    p = argparse.ArgumentParser()
    for a in ("--sim", "--scenario", "--work"):
        p.add_argument(a, required=True)
    args = p.parse_args()
    os.makedirs(args.work, exist_ok=True)
    scene = os.path.join(args.work, "rooms.yaml")  # about three seconds of computing: several progress updates
    subprocess.run([args.scenario, "generate", "rooms", "--agents", "6", "-o", scene], check=True, timeout=60)

    controller, terminal = pty.openpty()
    proc = subprocess.Popen([args.sim, scene, "--out", os.path.join(args.work, "tty")], stdin=terminal,
                            stdout=terminal, stderr=terminal, close_fds=True)
    os.close(terminal)
    seen = b""
    while True:
        try:
            chunk = os.read(controller, 4096)
        except OSError:  # the other side closed
            break
        if not chunk:
            break
        seen += chunk
    proc.wait(timeout=120)
    os.close(controller)
    text = seen.decode(errors="replace")
    lines = re.findall(r"\rswirl_sim: t = +([0-9.]+) s of [0-9.]+  arrived (\d+)  active (\d+)  failed (\d+)  "
                       r"deadlocked (\d+)", text)
    times = [float(t) for t, *_ in lines]
    check(proc.returncode == 0, f"swirl_sim on a terminal exited {proc.returncode}")
    check(len(lines) >= 2 and times == sorted(times) and times[-1] > times[0],
          f"on a terminal: {len(lines)} progress updates, rewritten in place, time advancing ({times[:4]} ...)")
    check(all(sum(int(n) for n in counts) == 6 for _, *counts in lines),
          "each update counts all six agents as arrived, active, failed or deadlocked")

    piped = subprocess.run([args.sim, scene, "--out", os.path.join(args.work, "pipe")], capture_output=True,
                           text=True, timeout=120)
    check(piped.returncode == 0 and "swirl_sim: t =" not in piped.stdout + piped.stderr,
          "through a pipe: no progress lines")
    finish("cli.progress")


if __name__ == "__main__":
    main()
