"""swirl_report RUN_DIR: the metrics of a run, printed and written to RUN_DIR/report.json, with the series
RUN_DIR/min_separation.csv and RUN_DIR/crf_activity.csv (docs/recording.md).

It reads only the run directory, so it works on a run that is still going on or whose world was killed: it
uses every complete step. Exit status 0, or 2 when RUN_DIR is not a run directory.
"""
import argparse
import csv
import io
import json
import math
import os

import numpy as np

import swirl_tools
from swirl_tools.runs import NotARun, complete_trajectory_text

# trajectories.csv columns: step,time,id,status,x,y,z,vx,vy,vz,ugx,ugy,ugz,ucrx,ucry,ucrz,uctx,ucty,uctz,uox,uoy,uoz
NUMERIC = [0, 1, 2, 4, 5, 6, 7, 8, 9, 13, 14, 15, 16, 17, 18]
STEP, TIME, ID, X, Y, Z, VX, VY, VZ, UCRX, UCRY, UCRZ, UCTX, UCTY, UCTZ = range(15)
PAIRWISE_LIMIT = 3000  # agents per step for the exact per-step separation (N^2 memory)


def fail(message):
    swirl_tools.fail("swirl_report", message)


def complete_steps(path):
    """The numeric columns and the statuses of every complete row (a half-written last line goes)."""
    try:
        _, body = complete_trajectory_text(path)
    except NotARun as e:
        fail(str(e))
    if not body:
        return np.zeros((0, len(NUMERIC))), []
    rows = np.loadtxt(io.StringIO(body), delimiter=",", usecols=NUMERIC, ndmin=2)
    statuses = [line.split(",", 4)[3] for line in body.splitlines()]
    return rows, statuses


def step_series(rows, statuses, radius):
    """Per step: the minimum separation among the bodies present, with the overlap pair-steps and the deepest
    penetration, and the CRF activity of eq. 15-16 (mean, max, agents with a CRF)."""
    separation, crf = [], []
    overlap_pair_steps, deepest = 0, 0.0
    if not len(rows):
        return separation, crf, overlap_pair_steps, deepest
    bounds = np.flatnonzero(np.diff(rows[:, STEP])) + 1
    starts = np.concatenate(([0], bounds))
    ends = np.concatenate((bounds, [len(rows)]))
    present = np.array([s not in ("left", "rejected") for s in statuses])
    r_of = np.array([radius.get(int(i), 0.0) for i in rows[:, ID]])
    for b, e in zip(starts, ends):
        t = rows[b, TIME]
        block = slice(b, e)
        here = present[block]
        pos = rows[block][here][:, [X, Y, Z]]
        rad = r_of[block][here]
        if 2 <= len(pos) <= PAIRWISE_LIMIT:
            d = np.linalg.norm(pos[:, None, :] - pos[None, :, :], axis=2) - rad[:, None] - rad[None, :]
            gaps = d[np.triu_indices(len(pos), 1)]
            separation.append((t, float(gaps.min())))
            overlap_pair_steps += int((gaps < 0).sum())
            deepest = max(deepest, float(-gaps.min()))
        u = rows[block][:, [UCRX, UCRY, UCRZ]] + rows[block][:, [UCTX, UCTY, UCTZ]]
        mag = np.linalg.norm(u, axis=1)
        crf.append((t, float(mag.mean()) if len(mag) else 0.0, float(mag.max()) if len(mag) else 0.0,
                    int((mag > 1e-12).sum())))
    return separation, crf, overlap_pair_steps, deepest


def open_stalls(events):
    """The stall still open at the end of the run, by agent: no progress, and no deadlock shown."""
    stalls = {}
    for e in events:
        if e["event"] == "stall":
            stalls[int(e["id"])] = {"since": float(e["time"]), "detail": e["detail"]}
        elif e["event"] in ("unstall", "arrive", "deadlock"):
            stalls.pop(int(e["id"]), None)
    return stalls


def build_report(run, summary, events, rows, statuses):
    radius = {a["id"]: a.get("radius", 0.0) for a in summary["agents"]}
    separation, crf, overlap_pair_steps, deepest = step_series(rows, statuses, radius)
    counted = [a for a in summary["agents"] if a["status"] != "rejected"]
    arrived = [a for a in counted if a["status"] == "arrived"]
    fates = {}
    for a in summary["agents"]:
        fates[a["status"]] = fates.get(a["status"], 0) + 1
    deadlock_reasons = {int(e["id"]): e["detail"] for e in events if e["event"] == "deadlock"}
    stalls = open_stalls(events)
    report = {
        "run": os.path.abspath(run),
        "scenario": summary.get("scenario"),
        "complete": summary.get("complete", True),
        "time": float(rows[-1, TIME]) if len(rows) else 0.0,
        "steps": int(rows[-1, STEP]) + 1 if len(rows) else 0,
        "agents": len(counted),
        "fates": fates,
        "arrival_rate": len(arrived) / len(counted) if counted else 0.0,
        "makespan": max((a["arrival_time"] for a in arrived), default=None) if len(arrived) == len(counted) else None,
        "last_arrival": max((a["arrival_time"] for a in arrived), default=None),
        "per_agent": [{k: a.get(k) for k in ("id", "status", "arrival_time", "path_length", "max_curvature")}
                      for a in summary["agents"]],
        "min_separation": min((s for _, s in separation), default=summary.get("min_separation")),
        "min_separation_time": min(separation, key=lambda x: x[1])[0] if separation else None,
        "overlap_pair_steps": overlap_pair_steps if separation else summary.get("overlaps"),
        "deepest_penetration": deepest,
        "contacts": sum(1 for e in events if e["event"] == "contact"),
        "obstacle_overlap_steps": summary.get("obstacle_overlaps"),
        "min_obstacle_clearance": summary.get("min_obstacle_clearance"),
        "deadlocked": [{"id": a["id"], "reason": deadlock_reasons.get(a["id"], "")} for a in summary["agents"]
                       if a["status"] == "deadlocked"],
        "stalled": [{"id": a["id"], **stalls[a["id"]]} for a in summary["agents"]
                    if a["status"] == "active" and a["id"] in stalls],
        "crf_active_time": sum(1 for c in crf if c[3] > 0) * summary.get("dt", 0.0),
        "crf_peak": max((c[2] for c in crf), default=0.0),
        "crf_last_active": max((c[0] for c in crf if c[3] > 0), default=None),
    }
    return report, separation, crf


def write_files(run, report, separation, crf):
    with open(os.path.join(run, "min_separation.csv"), "w") as f:
        f.write("time,min_separation\n")
        f.writelines(f"{t:.9g},{s:.9g}\n" for t, s in separation)
    with open(os.path.join(run, "crf_activity.csv"), "w") as f:
        f.write("time,mean_crf,max_crf,agents_with_crf\n")
        f.writelines(f"{t:.9g},{m:.9g},{x:.9g},{n}\n" for t, m, x, n in crf)
    tmp = os.path.join(run, "report.json.tmp")
    with open(tmp, "w") as f:
        json.dump(report, f, indent=1, allow_nan=False, default=lambda v: None)
    os.replace(tmp, os.path.join(run, "report.json"))


def show(v, unit="", digits=3):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{digits}f}{unit}"


def print_report(run, report):
    arrived = sum(1 for a in report["per_agent"] if a["status"] == "arrived")
    print(f"{report['scenario']}: {report['steps']} steps to t = {report['time']:.3f} s"
          + ("" if report["complete"] else " (run not complete)"))
    print(f"  arrival rate   {arrived} of {report['agents']} ({100 * report['arrival_rate']:.0f} %)"
          f"   makespan {show(report['makespan'], ' s')}   fates " +
          ", ".join(f"{k} {n}" for k, n in sorted(report["fates"].items())))
    print(f"  separation     min {show(report['min_separation'], ' m', 4)} at t = {show(report['min_separation_time'], ' s')}"
          f"   overlap pair-steps {report['overlap_pair_steps']}   deepest penetration {show(report['deepest_penetration'], ' m', 4)}"
          f"   contacts {report['contacts']}")
    print(f"  obstacles      min clearance {show(report['min_obstacle_clearance'], ' m', 4)}"
          f"   overlap agent-steps {report['obstacle_overlap_steps']}")
    print(f"  CRF            active {report['crf_active_time']:.2f} s, peak {report['crf_peak']:.3f} m/s, "
          f"last at t = {show(report['crf_last_active'], ' s')}")
    for d in report["deadlocked"]:
        print(f"  deadlocked     agent {d['id']}: {d['reason']}")
    for d in report["stalled"]:
        print(f"  stalled        agent {d['id']} since t = {d['since']:.2f} s: {d['detail']} (not shown to be a deadlock)")
    print("  agent  status      arrival [s]  path [m]  max curvature [1/m]")
    for a in report["per_agent"]:
        print(f"  {a['id']:5d}  {a['status']:10s}  {show(a['arrival_time'], '', 3):>11s}  "
              f"{show(a['path_length'], '', 3):>8s}  {show(a['max_curvature'], '', 4):>19s}")
    print(f"wrote {os.path.join(run, 'report.json')}, min_separation.csv, crf_activity.csv")


def main():
    p = argparse.ArgumentParser(prog="swirl_report", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("run_dir")
    p.add_argument("--quiet", "-q", action="store_true", help="write the files, print nothing")
    args = p.parse_args()
    run = args.run_dir
    for name in ("summary.json", "trajectories.csv"):
        if not os.path.isfile(os.path.join(run, name)):
            fail(f"{run}: no {name}; not a swirl run directory")
    with open(os.path.join(run, "summary.json")) as f:
        summary = json.load(f)
    events = []
    if os.path.isfile(os.path.join(run, "events.csv")):
        with open(os.path.join(run, "events.csv")) as f:
            events = [e for e in csv.DictReader(f) if e.get("event")]
    rows, statuses = complete_steps(os.path.join(run, "trajectories.csv"))
    report, separation, crf = build_report(run, summary, events, rows, statuses)
    write_files(run, report, separation, crf)
    if not args.quiet:
        print_report(run, report)
    return 0
