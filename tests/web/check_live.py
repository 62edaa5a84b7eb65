#!/usr/bin/python3
"""The live view in headless Chromium against a live multi-process run: Case 5 as nine processes in realtime,
with agent 3 killed (SIGKILL) and agent 9 added mid-run. The page must show the agents moving, and show the kill
and the add within a second of the world knowing them.

Usage: check_live.py --bin BUILD --root SOURCE --domain N --work DIR
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import time
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "process"))
from cdp import Browser  # noqa: E402
from harness import check, finish  # noqa: E402


def get(url):
    try:
        return json.load(urllib.request.urlopen(url, timeout=1))
    except (OSError, ValueError):
        return None


def main():
    p = argparse.ArgumentParser()
    for a in ("--bin", "--root", "--work"):
        p.add_argument(a, required=True)
    p.add_argument("--domain", type=int, required=True)
    args = p.parse_args()
    os.makedirs(args.work, exist_ok=True)
    port = 18000 + args.domain
    base = f"http://127.0.0.1:{port}"
    out = os.path.join(args.work, "run")
    shutil.rmtree(out, ignore_errors=True)
    world_saw = {}  # what /state first said, by the wall clock [ms since the epoch]
    # Chromium starts before the run does: under load its start-up can take longer than the 3 s before the kill.
    with Browser() as b:
        launcher = None
        try:
            launcher = subprocess.Popen(
                [sys.executable, os.path.join(args.root, "scripts", "launch"),
                 os.path.join(args.root, "scenarios", "paper", "case5-lanes.yaml"), "--out", out, "--bin", args.bin,
                 "--domain", str(args.domain), "--quiet", "--timeout", "120", "--world-arg=--mode=realtime",
                 f"--world-arg=--http={port}", "--kill", "3@3",
                 "--add", "{id: 9, start: [-11, 0], goal: [9, 0], prf: {kind: constant, velocity: [1, 0]}}@5"],
                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
            end = time.monotonic() + 30
            while get(base + "/state") is None and time.monotonic() < end and launcher.poll() is None:
                time.sleep(0.05)
            check(get(base + "/scene") is not None, f"the world serves the live view on {base}")
            b.navigate(base + "/")
            check(b.wait_for("window.swirlLive.polls > 0", 10) is not None, "the page polls the world")
            first_x = b.wait_for("(document.querySelector('circle.agent[data-id=\"1\"]') || {dataset: {}}).dataset.x", 10)
            page_saw = {}
            end = time.monotonic() + 60
            while time.monotonic() < end and launcher.poll() is None:
                st = get(base + "/state")
                now = time.time() * 1000.0
                if st and st.get("agents"):
                    for a in st["agents"]:
                        world_saw.setdefault((a["id"], a["status"]), now)
                        world_saw.setdefault((a["id"], "present"), now)
                seen = b.evaluate("JSON.stringify(window.swirlLive.seen)")
                for agent, statuses in json.loads(seen).items():
                    for status, at in statuses.items():
                        page_saw.setdefault((int(agent), status), at)
                        page_saw.setdefault((int(agent), "present"), at)
                # Both sides must have seen both events: the page can see one in the poll after ours.
                wanted = ((3, "failed"), (9, "present"))
                if all(k in page_saw and k in world_saw for k in wanted) and b.evaluate(
                        "!!document.querySelector('circle.agent.failed[data-id=\"3\"]')"):
                    break
                time.sleep(0.05)
            # Agent 1 moves until it reaches its finish line at x = -9: wait for the page to show it somewhere else.
            moved = first_x is not None and b.wait_for(
                f"(document.querySelector('circle.agent[data-id=\"1\"]') || {{dataset: {{}}}}).dataset.x != '{first_x}'", 10)
            later_x = b.evaluate("(document.querySelector('circle.agent[data-id=\"1\"]') || {dataset: {}}).dataset.x")
            check(moved and later_x is not None and float(later_x) != float(first_x),
                  f"the agents move on the page (agent 1 from x = {first_x} to {later_x})")
            for key, what in (((3, "failed"), "the kill of agent 3"), ((9, "present"), "the addition of agent 9")):
                w, pg = world_saw.get(key), page_saw.get(key)
                check(w is not None and pg is not None and pg - w <= 1000.0,
                      f"{what} shows on the page within a second of the world knowing it "
                      f"(page {'-' if pg is None or w is None else f'{pg - w:+.0f} ms'} after the world)")
            check(b.evaluate("!!document.querySelector('circle.agent.failed[data-id=\"3\"]')"),
                  "agent 3 is drawn as failed")
            log = b.evaluate("document.getElementById('log').textContent")
            check("agent 3 fail" in log and "agent 9 join" in log, "the page's log lists the failure and the join")
            errors = b.errors()
            check(not errors, f"no console errors: {errors}")
            output, _ = launcher.communicate(timeout=120)
            print(output[-2000:])
            check(launcher.returncode == 0, f"the run completed (launcher exit {launcher.returncode})")
        finally:
            if launcher is not None and launcher.poll() is None:
                os.killpg(launcher.pid, 9)
                launcher.wait()
    finish("web.live")


if __name__ == "__main__":
    main()
