#!/usr/bin/python3
"""Bad input through the programs' command lines and files: each gets a message naming file, line, field and value,
and exit 2."""
import argparse
import os
import subprocess
import sys

GOOD = """name: ok
dimension: 2
workspace: {min: [-10, -10], max: [10, 10]}
run: {dt: 0.01, duration: 20}
agents:
  - {id: 1, start: [-4, 0], goal: [4, 0]}
  - {id: 2, start: [4, 0], goal: [-4, 0]}
"""

# (name, text or None for a missing file, extra args, what the message must contain)
CASES = [
    ("unknown-key", GOOD.replace("duration: 20", "duration: 20, speed: 3"), [], [":4:", "run.speed", "'speed'"]),
    ("wrong-type", GOOD.replace("dt: 0.01", "dt: [1]"), [], [":4:", "run.dt", "[1]"]),
    ("negative-radius", GOOD.replace("{id: 2,", "{id: 2, radius: -1,"), [], [":7:", "agents[1].radius", "-1"]),
    ("delta-zero", GOOD.replace("{id: 1,", "{id: 1, delta: 0,"), [], [":6:", "agents[0].delta", "'0'"]),
    ("goal-in-obstacle", GOOD.replace("agents:", "obstacles: [{type: circle, center: [4, 0], radius: 1}]\nagents:"),
     [], [":7:", "agents[0].goal", "[4, 0]", "obstacles[0]"]),
    ("overlapping-starts", GOOD.replace("start: [4, 0]", "start: [-3, 0.5]"), [], [":7:", "agents[1].start", "[-3, 0.5]"]),
    ("not-yaml", "agents: [\n", [], ["not valid YAML"]),
    ("missing-file", None, [], ["missing.yaml"]),
    ("bad-option", GOOD, ["--integrator", "leapfrog"], ["leapfrog"]),
    ("no-out", GOOD, ["--no-out"], ["--out"]),
    ("safety-not-boolean", GOOD.replace("{id: 2,", "{id: 2, safety: maybe,"), [], [":7:", "agents[1].safety", "maybe"]),
    ("record-every-zero", GOOD.replace("duration: 20", "duration: 20, record: {every: 0}"), [],
     [":4:", "run.record.every", "'0'"]),
    ("record-every-fraction", GOOD.replace("duration: 20", "duration: 20, record: {every: 2.5}"), [],
     [":4:", "run.record.every", "2.5"]),
    ("record-trajectories-word", GOOD.replace("duration: 20", "duration: 20, record: {trajectories: some}"), [],
     [":4:", "run.record.trajectories", "some"]),
    ("record-unknown-key", GOOD.replace("duration: 20", "duration: 20, record: {often: 2}"), [],
     [":4:", "run.record.often", "'often'"]),
    ("record-every-flag-zero", GOOD, ["--record-every", "0"], ["--record-every", "0"]),
    ("duration-flag-nan", GOOD, ["--duration", "nan"], ["--duration", "nan"]),
    ("duration-flag-negative", GOOD, ["--duration", "-5"], ["--duration", "-5"]),
    ("duplicate-key", GOOD.replace("dimension: 2", "dimension: 2\ndimension: 3"), [],
     [":3:", "dimension", "twice", "line 2"]),
    ("duplicate-nested-key", GOOD.replace("{id: 2,", "{id: 2, radius: 1, radius: 2,"), [],
     [":7:", "agents[1].radius", "twice"]),
    ("kill-unknown-id", GOOD, ["--kill", "9@1"], ["--kill", "no agent 9", "9@1"]),
    ("kill-negative-time", GOOD, ["--kill", "1@-2"], ["--kill", "1@-2", ">= 0"]),
    ("freeze-no-duration", GOOD, ["--freeze", "1@2"], ["--freeze", "1@2", "SECONDS"]),
    ("add-malformed", GOOD, ["--add", "7:1,2@3"], ["--add", "7:1,2@3"]),
    ("add-existing-id", GOOD, ["--add", "2:0,5:0,-5@3"], ["--add", "agent 2 is already in the run"]),
    ("leave-not-a-time", GOOD, ["--leave", "1@soon"], ["--leave", "'soon'"]),
    ("dynamics-unknown-model", GOOD.replace("{id: 2,", "{id: 2, dynamics: {model: tank},"), [],
     [":7:", "agents[1].dynamics.model", "tank"]),
    ("dynamics-limit-zero", GOOD.replace("{id: 2,", "{id: 2, dynamics: {model: unicycle, max_turn_rate: 0},"), [],
     [":7:", "agents[1].dynamics.max_turn_rate", "'0'"]),
    ("dynamics-limit-of-another-model",
     GOOD.replace("{id: 2,", "{id: 2, dynamics: {model: double_integrator, max_turn_rate: 2},"), [],
     [":7:", "agents[1].dynamics.max_turn_rate", "double_integrator model has no max_turn_rate"]),
]


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--sim", required=True)
    p.add_argument("--agent", required=True)
    p.add_argument("--world", required=True)
    p.add_argument("--scenario", required=True)
    p.add_argument("--audit", required=True)
    p.add_argument("--work", required=True)
    args = p.parse_args()
    os.makedirs(args.work, exist_ok=True)
    failures = 0
    good = os.path.join(args.work, "good.yaml")
    with open(good, "w") as f:
        f.write(GOOD)
    bad = os.path.join(args.work, "bad-agent-file.yaml")
    with open(bad, "w") as f:
        f.write(GOOD.replace("{id: 2,", "{id: 2, delta: -1,"))
    robots = os.path.join(args.work, "robots.yaml")
    with open(robots, "w") as f:
        f.write(GOOD.replace("agents:", "agent_defaults: {dynamics: {model: unicycle, max_acceleration: 1}}\nagents:"))
    # Records that swirl_audit cannot read: the message names the file, the line, the column and the value.
    records = {}
    for name, rows in (("nan", "0,0,1,active,nan,0,0\n"), ("unknown-id", "0,0,77,active,1,0,0\n"),
                       ("no-id-column", ""), ("no-rows", None),
                       ("repeated-row", "0,0,1,active,-4,0,0\n0,0,1,active,-4,0,0\n")):
        records[name] = os.path.join(args.work, "record-" + name)
        os.makedirs(records[name], exist_ok=True)
        header = "step,time,id,status,x,y,z\n" if rows != "" else "step,time,ident,status,x,y,z\n"
        with open(os.path.join(records[name], "trajectories.csv"), "w") as f:
            f.write(header + (rows or ""))
    # The processes: they must refuse before they join any DDS domain.
    process_cases = [
        ("agent-robot-in-a-scene-of-discs", [args.agent, "-s", good, "--spec", "{id: 3, start: [0, 6], goal: [0, -6], "
                                             "dynamics: {model: double_integrator, max_acceleration: 1}}"],
         ["--spec", "agent 3", "double_integrator", "the world moves it as single_integrator"]),
        ("agent-other-model-than-the-defaults", [args.agent, "-s", robots, "--spec", "{id: 3, start: [0, 6], goal: "
                                                 "[0, -6], dynamics: {model: double_integrator, max_acceleration: 1}}"],
         ["--spec", "agent 3", "the world moves it as unicycle"]),
        ("world-robots-realtime", [args.world, robots, "--out", os.path.join(args.work, "w5"), "--mode", "realtime"],
         ["robots.yaml: agents[0].dynamics.model", "unicycle", "--mode realtime"]),
        ("agent-wrong-size", [args.agent, "-s", good, "--id", "5", "--start", "1,2,3", "--goal", "0,0"], ["--start", "1,2,3"]),
        ("agent-not-a-number", [args.agent, "-s", good, "--id", "5", "--start", "1,x", "--goal", "0,0"], ["--start", "1,x"]),
        ("agent-unlisted", [args.agent, "-s", good, "--id", "5"], ["--start", "agent 5"]),
        ("agent-spec", [args.agent, "-s", good, "--spec", "{id: 3, start: [0, 6], goal: [0, -6], radius: -1}"],
         ["--spec", "agent.radius", "-1"]),
        ("agent-bad-scenario", [args.agent, "-s", bad, "--id", "1"], [":7:", "agents[1].delta", "-1"]),
        ("agent-negative-radius-flag", [args.agent, "-s", good, "--id", "1", "--radius", "-2"], ["--radius"]),
        ("agent-ids-backwards", [args.agent, "-s", good, "--ids", "2-1"], ["--ids", "2-1", "backwards"]),
        ("agent-ids-unlisted", [args.agent, "-s", good, "--ids", "1-3"], ["--ids", "agent 3", "not in the scenario"]),
        ("agent-ids-with-start", [args.agent, "-s", good, "--ids", "1-2", "--start", "0,0"], ["--ids", "--start"]),
        ("agent-ids-not-ids", [args.agent, "-s", good, "--ids", "1,x"], ["--ids", "'x'"]),
        ("agent-discovery-server", [args.agent, "-s", good, "--id", "1", "--discovery-server", "127.0.0.1:x"],
         ["--discovery-server", "127.0.0.1:x"]),
        ("world-rematch-after", [args.world, good, "--out", os.path.join(args.work, "w4"), "--rematch-after", "0"],
         ["--rematch-after", "0"]),
        ("agent-fault", [args.agent, "-s", good, "--id", "1", "--fault", "bogus"], ["--fault", "bogus"]),
        ("world-discovery-server", [args.world, good, "--out", os.path.join(args.work, "w3"), "--discovery-server",
                                    "1.2.3.4:99999"], ["--discovery-server", "1.2.3.4:99999"]),
        ("world-bad-mode", [args.world, good, "--out", os.path.join(args.work, "w1"), "--mode", "fast"], ["--mode", "fast"]),
        ("world-bad-scenario", [args.world, bad, "--out", os.path.join(args.work, "w2")], [":7:", "agents[1].delta"]),
        ("scenario-unknown-kind", [args.scenario, "generate", "spiral"], ["kind", "spiral"]),
        ("scenario-no-agents", [args.scenario, "generate", "circle", "--agents", "0"], ["--agents", "0"]),
        ("scenario-negative-radius", [args.scenario, "generate", "maze", "--radius", "-1"], ["--radius", "-1"]),
        ("scenario-too-many-for-the-maze", [args.scenario, "generate", "maze", "--agents", "500", "--cells", "2"],
         ["agents: 500", "--cells"]),
        ("scenario-harmonic-grid-too-big", [args.scenario, "generate", "rooms", "--agents", "3000", "--cells", "64"],
         ["prf.cell", "4e6"]),
        ("scenario-check-bad-file", [args.scenario, "check", bad], [":7:", "agents[1].delta", "-1"]),
        ("world-resume-and-scenario", [args.world, good, "--resume", args.work], ["--resume", "neither"]),
        ("world-resume-nowhere", [args.world, "--resume", os.path.join(args.work, "nowhere")], ["--resume", "nowhere"]),
        ("world-resume-not-a-run", [args.world, "--resume", args.work], ["--resume", "not a run directory"]),
        ("world-no-out", [args.world, good], ["--out"]),
        ("audit-not-a-number", [args.audit, good, records["nan"]], ["trajectories.csv:2:", "x", "nan"]),
        ("audit-unknown-id", [args.audit, good, records["unknown-id"]], ["trajectories.csv:2:", "id", "77"]),
        ("audit-no-id-column", [args.audit, good, records["no-id-column"]], ["trajectories.csv:1:", "id"]),
        ("audit-no-rows", [args.audit, good, records["no-rows"]], ["trajectories.csv:1:", "no step to audit"]),
        ("audit-run-without-scenario", [args.audit, records["nan"]], ["record-nan/scenario.yaml"]),
        ("audit-repeated-row", [args.audit, good, records["repeated-row"]],
         ["trajectories.csv:3:", "id", "a second row of this agent in step 0"]),
        ("world-bad-domain", [args.world, good, "--out", os.path.join(args.work, "w3"), "--domain", "999"], ["--domain", "999"]),
    ]
    for name, cmd, expected in process_cases:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=30)
        message = (proc.stderr + proc.stdout).strip()
        ok = proc.returncode == 2 and all(e in message for e in expected)
        print(("ok   " if ok else "FAIL ") + f"{name}: exit {proc.returncode}: {message}")
        failures += not ok
    ok = not os.path.exists(os.path.join(args.work, "w2", "summary.json"))
    print(("ok   " if ok else "FAIL ") + "a world refused for its scenario writes no run")
    failures += not ok
    # Broken conditions of the paper are warnings: the run goes on, and the user is told the guarantee is void.
    zones = os.path.join(args.work, "overlapping-target-zones.yaml")
    with open(zones, "w") as f:
        f.write(GOOD.replace("goal: [-4, 0]", "goal: [2, 1]"))
    proc = subprocess.run([args.sim, zones, "--out", os.path.join(args.work, "zones-run")], capture_output=True,
                          text=True, timeout=60)
    ok = proc.returncode == 0 and all(e in proc.stderr for e in
                                      ["warning:", ":7:", "agents[1].goal", "eq. 3", "convergence guarantee"])
    print(("ok   " if ok else "FAIL ") + f"overlapping target zones warn and run: exit {proc.returncode}: "
          f"{proc.stderr.strip()}")
    failures += not ok
    proc = subprocess.run([args.scenario, "check", zones], capture_output=True, text=True, timeout=30)
    ok = proc.returncode == 0 and "eq. 3" in proc.stdout and "1 warning(s)" in proc.stdout
    print(("ok   " if ok else "FAIL ") + f"swirl_scenario check prints the warning: exit {proc.returncode}: "
          f"{proc.stdout.strip()}")
    failures += not ok
    for name, text, extra, expected in CASES:
        path = os.path.join(args.work, name + ".yaml") if text is not None else os.path.join(args.work, "missing.yaml")
        if text is not None:
            with open(path, "w") as f:
                f.write(text)
        out = os.path.join(args.work, name + "-run")
        cmd = [args.sim, path]
        cmd += [] if "--no-out" in extra else ["--out", out]
        cmd += [e for e in extra if e != "--no-out"]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=30)
        message = proc.stderr.strip()
        ok = proc.returncode == 2 and all(e in message for e in expected)
        if text is not None and "--no-out" not in extra and "bad-option" != name:
            ok = ok and not os.path.exists(os.path.join(out, "summary.json"))
        print(("ok   " if ok else "FAIL ") + f"{name}: exit {proc.returncode}: {message}")
        failures += not ok
    print(f"{len(CASES) + len(process_cases) + 3 - failures} passed, {failures} failed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
