"""Helpers for tests that run real swirl processes over real Fast DDS on loopback.

Every test gets its own DDS domain id (from ctest) and its own run directory, waits on conditions with bounded
timeouts, and kills every process it started, whatever happens.
"""
import csv
import json
import os
import signal
import subprocess
import sys
import time

FAILURES = []


def check(condition, message):
    print(("ok   " if condition else "FAIL ") + message, flush=True)
    if not condition:
        FAILURES.append(message)
    return condition


def finish(name):
    print(f"{name}: {len(FAILURES)} failed check(s)")
    sys.exit(1 if FAILURES else 0)


class Processes:
    """Starts each process in its own process group and kills them all on exit."""

    def __init__(self, bin_dir, domain, work):
        self.bin = bin_dir
        self.domain = domain
        self.work = work
        self.children = []
        os.makedirs(work, exist_ok=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        for p in self.children:
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
        for p in self.children:
            p.wait()
            p.log.close()
        return False

    def start(self, name, cmd):
        log = open(os.path.join(self.work, name + ".log"), "w")
        env = dict(os.environ, SWIRL_DOMAIN=str(self.domain))
        p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)
        p.log = log
        p.name = name
        self.children.append(p)
        return p

    def world(self, scenario, out, *extra):
        return self.start("world", [os.path.join(self.bin, "world", "swirl_world"), scenario, "--out", out,
                                    "--domain", str(self.domain), *extra])

    def agent(self, name, *args):
        return self.start(name, [os.path.join(self.bin, "agent", "swirl_agent"), "--domain", str(self.domain), *args])

    def log_of(self, p):
        p.log.flush()
        with open(os.path.join(self.work, p.name + ".log")) as f:
            return f.read()


def wait_for(condition, timeout, what):
    """Polls `condition` until it is true or `timeout` seconds pass; returns whether it became true."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if condition():
            return True
        time.sleep(0.02)
    print(f"FAIL waited {timeout} s for {what}")
    FAILURES.append(f"timed out waiting for {what}")
    return False


def exited(p, timeout):
    try:
        p.wait(timeout=timeout)
        return True
    except subprocess.TimeoutExpired:
        return False


def summary(out):
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def events(out):
    path = os.path.join(out, "events.csv")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [r for r in csv.DictReader(f) if r.get("event")]


def sim_time(out):
    """The simulation time of the last complete row of trajectories.csv."""
    path = os.path.join(out, "trajectories.csv")
    try:
        with open(path, "rb") as f:
            f.seek(0, os.SEEK_END)
            f.seek(max(0, f.tell() - 4096))
            lines = f.read().decode(errors="replace").split("\n")[:-1]
    except OSError:
        return -1.0
    for line in reversed(lines):
        cells = line.split(",")
        if len(cells) > 2 and cells[0].isdigit():
            return float(cells[1])
    return -1.0


def trajectories(out):
    rows = {}
    with open(os.path.join(out, "trajectories.csv")) as f:
        for r in csv.DictReader(f):
            rows[(int(r["step"]), int(r["id"]))] = r
    return rows


def launch(root, bin_dir, domain, scenario, out, *extra, timeout=300):
    cmd = [sys.executable, os.path.join(root, "scripts", "launch"), scenario, "--out", out, "--domain", str(domain),
           "--bin", bin_dir, "--quiet", *extra]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    print(proc.stdout[-3000:], proc.stderr[-3000:], sep="\n")
    return proc


def statuses(s):
    return {a["id"]: a["status"] for a in s["agents"]}
