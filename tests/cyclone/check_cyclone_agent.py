#!/usr/bin/python3
"""A stranger's agent, on another vendor's DDS: tests/cyclone/cyclone_agent.c is written against docs/interface.md
and idl/swirl.idl alone, on Cyclone DDS. With swirl_world (Fast DDS) and a swirl_agent:
  1. it joins, is admitted, answers every step and arrives, and the lockstep run completes;
  2. it leaves mid-run: one leave event, and none of its five leaving copies counted as a refusal;
  3. with the id of an agent already in the run it is rejected (duplicate id) and exits 3;
  4. with Cyclone's default participant lease (10 s) it is rejected, with the reason, and exits 3;
  5. with XCDR2 instead of XCDR1 it is never answered (its samples are dropped), and the world's event log says why.
The refusals run in realtime mode: a lockstep run of this scene is over in a few wall seconds."""
import argparse
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "process"))
from harness import Processes, check, events, exited, finish, summary, wait_for  # noqa: E402

SCENE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "cyclone-scene.yaml")
AGENT_2 = ["2", "-6", "-4", "6", "-4", "0.5", "1.0"]  # its scenario entry: id, start, goal, radius, delta


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--bin", required=True)
    p.add_argument("--agent", required=True, help="the cyclone_agent program")
    p.add_argument("--domain", type=int, required=True)
    p.add_argument("--work", required=True)
    a = p.parse_args()
    d = str(a.domain)
    shutil.rmtree(a.work, ignore_errors=True)  # an old run's events.csv would answer the waits below

    out = os.path.join(a.work, "arrives")
    with Processes(a.bin, a.domain, os.path.join(a.work, "arrives-logs")) as ps:
        world = ps.world(SCENE, out)
        ps.agent("agent-1", "--scenario", SCENE, "--id", "1")
        stranger = ps.start("cyclone-2", [a.agent, d, *AGENT_2, "--timeout", "100"])
        check(exited(world, 120) and world.returncode == 0, f"the world finished ({world.returncode})")
        check(exited(stranger, 20) and stranger.returncode == 0,
              f"the Cyclone agent exited 0 ({stranger.returncode}): {ps.log_of(stranger).strip()[-200:]}")
    fates = {ag["id"]: ag["status"] for ag in summary(out)["agents"]}
    check(fates == {1: "arrived", 2: "arrived"}, f"both agents arrived, the Cyclone one included: {fates}")
    check(summary(out)["overlaps"] == 0, "no overlap")
    refused = [e for e in events(out) if e["event"] == "command_rejected"]
    check(not refused, f"none of its commands was refused ({len(refused)})")

    out = os.path.join(a.work, "leaves")
    with Processes(a.bin, a.domain, os.path.join(a.work, "leaves-logs")) as ps:
        world = ps.world(SCENE, out)
        ps.agent("agent-1", "--scenario", SCENE, "--id", "1")
        leaver = ps.start("cyclone-2", [a.agent, d, *AGENT_2, "--leave-at", "2", "--timeout", "100"])
        check(exited(leaver, 60) and leaver.returncode == 0, f"the Cyclone agent left and exited 0 ({leaver.returncode})")
        check(wait_for(lambda: any(e["event"] == "leave" and e["id"] == "2" for e in events(out)), 30,
                       "its leave to be recorded"), "the world recorded its leave")
        check(exited(world, 120) and world.returncode == 0, f"the world finished ({world.returncode})")
    ev = events(out)
    check(sum(1 for e in ev if e["event"] == "leave" and e["id"] == "2") == 1, "one leave event for agent 2")
    check(not any(e["event"] == "command_rejected" and e["id"] == "2" for e in ev),
          "none of its five leaving copies was refused")
    fates = {ag["id"]: ag["status"] for ag in summary(out)["agents"]}
    check(fates.get(2) == "left" and fates.get(1) == "arrived", f"agent 2 left, agent 1 arrived: {fates}")

    # Refusals, in a realtime run (a lockstep one is over in a few wall seconds).
    out = os.path.join(a.work, "refused")
    with Processes(a.bin, a.domain, os.path.join(a.work, "refused-logs")) as ps:
        world = ps.world(SCENE, out, "--mode", "realtime", "--start-timeout", "5")
        ps.agent("agent-1", "--scenario", SCENE, "--id", "1")
        check(wait_for(lambda: any(e["event"] == "admit" and e["id"] == "1" for e in events(out)), 30,
                       "agent 1's admission"), "agent 1 was admitted")
        # The same id again, while agent 1 runs: a duplicate of agent 1 is refused.
        twin = ps.start("cyclone-1", [a.agent, d, "1", "-6", "4", "6", "4", "0.5", "1.0", "--timeout", "30"])
        # Cyclone's default participant lease (10 s): refused at admission, with the reason.
        slow = ps.start("cyclone-lease", [a.agent, d, "7", "0", "0", "1", "1", "0.3", "0.5", "--lease", "0",
                                          "--timeout", "40"])
        check(exited(twin, 40) and twin.returncode == 3 and "duplicate id" in ps.log_of(twin),
              f"a Cyclone agent with agent 1's id was rejected and exited 3 ({twin.returncode}): "
              f"{ps.log_of(twin).strip()[-200:]}")
        check(exited(slow, 50) and slow.returncode == 3 and "lease is 10 s" in ps.log_of(slow),
              f"a Cyclone agent with a 10 s lease was rejected and exited 3 ({slow.returncode}): "
              f"{ps.log_of(slow).strip()[-200:]}")
        # XCDR2 instead of swirl's XCDR1: it cannot match, it hears nothing, and the world says why.
        xcdr2 = ps.start("cyclone-xcdr2", [a.agent, d, "8", "0", "-2", "1", "-2", "0.3", "0.5", "--representation", "2",
                                           "--timeout", "6"])
        check(exited(xcdr2, 20) and xcdr2.returncode == 1, f"an XCDR2 Cyclone agent was never answered ({xcdr2.returncode})")
        warned = [e["detail"] for e in events(out) if e["event"] == "incompatible_qos"]
        check(any("swirl/announce offers no XCDR1" in w for w in warned),
              f"the world said its announcement writer offers no XCDR1: {warned}")
        check(exited(world, 120) and world.returncode == 0, f"the world finished ({world.returncode})")
    fates = [(ag["id"], ag["status"]) for ag in summary(out)["agents"]]
    check((1, "arrived") in fates, f"agent 1 arrived (the rejected twin and agent 7 are recorded as such): {fates}")
    finish("cyclone.agent")


if __name__ == "__main__":
    sys.exit(main())
