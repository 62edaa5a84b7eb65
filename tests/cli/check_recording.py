#!/usr/bin/python3
"""What a run records, as a user sets it: run.record in the scenario, or swirl_sim's --record-every and
--no-trajectories. The same run recorded every step, every 10th step and with no rows at all has the same
summary.json and the same events.csv: every metric is computed from every step whatever is written. The rows that
are written are exactly the steps asked for, and swirl_report reads every one of these runs. swirl_world, with
agent processes over DDS, records what run.record asks for as well."""
import argparse
import csv
import json
import os
import re
import subprocess
import sys


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--sim", required=True)
    p.add_argument("--report", required=True)
    p.add_argument("--scenario", required=True, help="a scenario with obstacles, to be killed into")
    p.add_argument("--work", required=True)
    p.add_argument("--launch", help="scripts/launch, to run the scene every 10 with real processes")
    p.add_argument("--bin", help="the directory with swirl_world and swirl_agent")
    p.add_argument("--domain", type=int, default=0)
    a = p.parse_args()
    os.makedirs(a.work, exist_ok=True)
    with open(a.scenario) as f:
        text = f.read()
    failures = 0

    def check(ok, what):
        nonlocal failures
        print(("ok   " if ok else "FAIL ") + what)
        failures += not ok

    def scene_with(record):
        # The run block in flow style gains a record key; the rest of the scenario is left as it is.
        edited, n = re.subn(r"^run: \{", "run: {record: " + record + ", ", text, count=1, flags=re.M)
        if n != 1:
            sys.exit(f"{a.scenario}: no 'run: {{...}}' line to add run.record to")
        path = os.path.join(a.work, "scene-" + re.sub(r"\W+", "-", record).strip("-") + ".yaml")
        with open(path, "w") as f:
            f.write(edited)
        return path

    def run(name, scenario, *flags, arrivals=True):
        out = os.path.join(a.work, name)
        proc = subprocess.run([a.sim, scenario, "--out", out, "--quiet", "--kill", "3@4", *flags],
                              capture_output=True, text=True, timeout=300)
        check(proc.returncode == 0, f"{name}: swirl_sim exited 0 ({proc.returncode}) {proc.stderr[-400:]}")
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
        with open(os.path.join(out, "events.csv")) as f:
            events = f.read()
        with open(os.path.join(out, "trajectories.csv")) as f:
            rows = list(csv.DictReader(f))
        report = subprocess.run([a.report, out], capture_output=True, text=True, timeout=120)
        check(report.returncode == 0 and ("arrived" in report.stdout or not arrivals),
              f"{name}: swirl_report reads it ({report.returncode}) {report.stderr[-300:]}")
        return summary, events, rows

    full, full_events, full_rows = run("every-1", a.scenario)
    tenth, tenth_events, tenth_rows = run("every-10", scene_with("{every: 10}"))
    none, none_events, none_rows = run("no-rows", scene_with("{trajectories: false}"))
    flags, flags_events, flag_rows = run("flags", a.scenario, "--record-every", "7")
    off, _, off_rows = run("flag-off", scene_with("{every: 3}"), "--no-trajectories")
    cut, _, _ = run("duration", a.scenario, "--duration", "2", arrivals=False)

    agents = len(full["agents"])
    check(full["steps"] > 100 and len(full_rows) >= agents * full["steps"],
          f"every step recorded by default: {len(full_rows)} rows for {full['steps']} steps of {agents} agents")
    check(any(e for e in full_events.splitlines() if ",failed," in e or "killed" in e),
          "the kill is in events.csv")
    for name, summary, events in [("every 10", tenth, tenth_events), ("no rows", none, none_events),
                                  ("--record-every 7", flags, flags_events)]:
        check(summary == full, f"{name}: summary.json equals the run recorded every step "
                               f"(min separation {summary['min_separation']}, overlaps {summary['overlaps']})")
        check(events == full_events, f"{name}: events.csv equals the run recorded every step")
    check(all(ag["max_curvature"] > 0 and ag["path_length"] > 0 for ag in none["agents"] if ag["id"] != 3),
          "without rows, every survivor still has its path length and curvature")
    for name, rows, every in [("every 10", tenth_rows, 10), ("--record-every 7", flag_rows, 7)]:
        steps = sorted({int(r["step"]) for r in rows})
        check(steps and all(s % every == 0 for s in steps) and steps == list(range(0, steps[-1] + 1, every)),
              f"{name}: rows at steps 0, {every}, 2x{every}, ...: {steps[:4]} ... {steps[-1] if steps else None}")
    check(not none_rows and not off_rows, f"no rows without trajectories: {len(none_rows)} and {len(off_rows)} "
                                          "(--no-trajectories overrides run.record.every)")
    check(cut["time"] <= 2.0 + cut["dt"] and cut["time"] < full["time"] and cut["steps"] < full["steps"],
          f"--duration 2 ends the run at 2 s: {cut['time']} s and {cut['steps']} steps, against {full['time']} s")
    full_by_key = {(r["step"], r["id"]): r for r in full_rows}
    check(all(full_by_key[(r["step"], r["id"])] == r for r in tenth_rows),
          "each row of the sparse record equals the same step's row of the full record")

    if a.launch:
        out = os.path.join(a.work, "world-every-10")
        proc = subprocess.run([sys.executable, a.launch, scene_with("{every: 10}"), "--out", out, "--bin", a.bin,
                               "--domain", str(a.domain), "--quiet", "--timeout", "120"],
                              capture_output=True, text=True, timeout=180)
        check(proc.returncode == 0, f"scripts/launch ran the scene recorded every 10 ({proc.returncode}) "
                                    f"{proc.stderr[-400:]}")
        with open(os.path.join(out, "summary.json")) as f:
            world = json.load(f)
        with open(os.path.join(out, "trajectories.csv")) as f:
            steps = sorted({int(r["step"]) for r in csv.DictReader(f)})
        check(steps and steps == list(range(0, steps[-1] + 1, 10)) and world["steps"] - steps[-1] < 10 and
              sum(ag["status"] == "arrived" for ag in world["agents"]) == agents,
              f"swirl_world wrote rows every 10 steps ({steps[:3]} ... {steps[-1] if steps else None}) of "
              f"{world['steps']}, and every agent arrived")
    print(f"recording: {failures} failed check(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
