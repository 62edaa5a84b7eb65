#!/usr/bin/python3
"""A slice of the campaign, as a user would run it: swirl_campaign over seeded scenes of every kind, with kills and
freezes, in-process on both cores, with the motion models of --models; then its campaign.json must show no overlap
of any kind, no scene that failed to run, no deadlock verdict that a tenfold window disproves, every model drawn
with its own arrival rate (at least --min-robot-arrival for each robot model), and, for single integrators, at
least --min-arrival of the survivors arriving among those for whom a way exists (the goal is 99.5 %;
docs/guarantees.md has where it stands). campaign.csv has a row per scene. A scene exported with --export and run with the swirl_sim command it prints gives the same counts."""
import argparse
import csv
import json
import os
import subprocess
import sys


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--campaign", required=True)
    p.add_argument("--sim", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--scenes", type=int, default=200)
    p.add_argument("--max-agents", type=int, default=120)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--models", default="single_integrator")
    p.add_argument("--shapes", default="disc")
    p.add_argument("--min-arrival", type=float, default=0.995, help="for single integrators (the goal)")
    p.add_argument("--min-robot-arrival", type=float, default=0.0, help="for each robot model")
    p.add_argument("--min-shape-arrival", type=float, default=0.0, help="for each shape but the disc")
    a = p.parse_args()
    out = os.path.join(a.work, "campaign-" + a.models.replace(",", "-") + "-" + a.shapes.replace(",", "-"))
    campaign = [a.campaign, "--seed", str(a.seed), "--max-agents", str(a.max_agents), "--models", a.models,
                "--shapes", a.shapes]
    proc = subprocess.run(campaign + ["--scenes", str(a.scenes), "--out", out], capture_output=True, text=True,
                          timeout=900)
    print(proc.stdout, proc.stderr[-2000:], sep="\n")
    failures = 0

    def check(ok, what):
        nonlocal failures
        print(("ok   " if ok else "FAIL ") + what)
        failures += not ok

    check(proc.returncode == 0, f"swirl_campaign exited 0 (every promise held): {proc.returncode}")
    with open(os.path.join(out, "campaign.json")) as f:
        c = json.load(f)
    check(c["scenes"] == a.scenes and len(c["rows"]) == a.scenes, f"{c['scenes']} scenes ran")
    check(len({r["kind"] for r in c["rows"]}) == 7, f"every generator kind was drawn: {sorted({r['kind'] for r in c['rows']})}")
    check(sum(bool(r["faults"]) for r in c["rows"]) > a.scenes // 3, "many scenes had kills or freezes")
    check(c["scene_errors"] == 0, f"no scene failed to run ({c['scene_errors']})")
    check(c["agent_overlap_pair_steps"] == 0 and c["obstacle_overlap_agent_steps"] == 0,
          f"no overlap: {c['agent_overlap_pair_steps']} agent pair-steps, {c['obstacle_overlap_agent_steps']} obstacle")
    check(c["false_deadlock_verdicts"] == 0,
          f"no false deadlock verdict ({c['false_deadlock_verdicts']} of {c['deadlock_verdicts']})")
    # Every model and every shape drawn, each with its own totals and, but for the paper's own, a floor.
    for drawn, part, column, paper, floor in ((a.models, "by_model", "model", "single_integrator", a.min_robot_arrival),
                                              (a.shapes, "by_shape", "shape", "disc", a.min_shape_arrival)):
        names = sorted(drawn.split(","))
        check(sorted(c[part]) == names and sorted({r[column] for r in c["rows"]}) == names,
              f"every {column} drawn, each with its own totals: {sorted(c[part])}")
        for name, t in sorted(c[part].items()):
            rate = t["survivor_arrival_rate_where_a_way_exists"]
            print(f"     {name}: {t['scenes']} scenes, {100 * rate:.2f} % of "
                  f"{t['survivors'] - t['survivors_blocked']} survivors arrived")
            if name != paper and floor > 0:
                check(rate >= floor, f"{name}: {100 * rate:.2f} % arrived (at least {100 * floor:.0f} %)")
    if "single_integrator" in c["by_model"] and a.min_arrival > 0:
        t = c["by_model"]["single_integrator"]
        rate = t["survivor_arrival_rate_where_a_way_exists"]
        check(rate >= a.min_arrival, f"{100 * rate:.2f} % (at least {100 * a.min_arrival:.0f} %) of the single "
                                     f"integrators for whom a way exists arrived ({t['survivors_arrived']} of "
                                     f"{t['survivors'] - t['survivors_blocked']})")
    with open(os.path.join(out, "campaign.csv")) as f:
        rows = list(csv.DictReader(f))
    check(len(rows) == a.scenes and sum(int(r["survivors_arrived"]) for r in rows) == c["survivors_arrived"],
          "campaign.csv has a row per scene, and its counts add up to the totals")

    # The scene with faults that ran fastest, exported and run again by hand, as a user looking into it would.
    row = min((r for r in c["rows"] if r["faults"] and not r["error"]), key=lambda r: r["seconds"])
    export = subprocess.run(campaign + ["--export", str(row["index"]), "--out", os.path.join(a.work, "export")],
                            capture_output=True, text=True, timeout=60)
    command = export.stdout.split()
    check(export.returncode == 0 and command[:1] == ["swirl_sim"],
          f"--export {row['index']} printed a swirl_sim command: {export.stdout.strip()} {export.stderr.strip()}")
    if command[:1] == ["swirl_sim"]:
        rerun = subprocess.run([a.sim] + command[1:] + ["--quiet", "--no-trajectories"], capture_output=True,
                               text=True, timeout=300)
        summary_path = command[command.index("--out") + 1] + "/summary.json"
        check(rerun.returncode == 0 and os.path.exists(summary_path), f"the exported scene ran: {rerun.stderr[-500:]}")
        if os.path.exists(summary_path):
            with open(summary_path) as f:
                s = json.load(f)
            killed = {int(command[k + 1].split("@")[0]) for k in range(len(command) - 1) if command[k] == "--kill"}
            arrived = sum(ag["status"] == "arrived" and ag["id"] not in killed for ag in s["agents"])
            check(s["steps"] == row["steps"] and arrived == row["survivors_arrived"],
                  f"scene {row['index']} run alone: {s['steps']} steps and {arrived} survivors arrived, against the campaign's "
                  f"{row['steps']} and {row['survivors_arrived']}")
    print(f"campaign: {failures} failed check(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
