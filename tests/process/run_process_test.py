#!/usr/bin/python3
"""The distributed runtime, tested with real world and agent processes over Fast DDS on loopback.

Usage: run_process_test.py TEST --bin BUILD_DIR --root SOURCE_DIR --domain N --work DIR
"""
import argparse
import contextlib
import csv
import math
import os
import re
import signal
import struct
import subprocess
import sys
import time

sys.path[:0] = [os.path.dirname(os.path.abspath(__file__)),
                os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")]
from swirl_tools import procs  # noqa: E402
from harness import (Processes, check, events, exited, finish, launch, sim_time, statuses, summary,  # noqa: E402
                     trajectories, wait_for)


def skip():
    """The exit status of a test that cannot run here: 77, which ctest counts as skipped, or, with
    SWIRL_REQUIRE_ALL_TESTS=1 (as .ci/run sets), 1: under CI a skip must not hide."""
    if os.environ.get("SWIRL_REQUIRE_ALL_TESTS") == "1":
        print("FAIL: SWIRL_REQUIRE_ALL_TESTS=1, and this test cannot run here")
        return 1
    return 77


def scenario(args, name):
    return os.path.join(args.root, "scenarios", "paper", name + ".yaml")


def sh(*cmd):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=30)


@contextlib.contextmanager
def loopback_namespace(ns, *setup, what="a network namespace", needs="root and iproute2"):
    """A network namespace of its own with its loopback up and `setup` (commands run inside it) done, deleted at the
    end. The test is skipped (see skip()) when it cannot be made here."""
    sh("ip", "netns", "del", ns)
    try:
        steps = [sh("ip", "netns", "add", ns)]
        for cmd in (["ip", "link", "set", "lo", "up"], *setup):
            if steps[-1].returncode == 0:
                steps.append(sh("ip", "netns", "exec", ns, *cmd))
        bad = next((r for r in steps if r.returncode != 0), None)
        if bad is not None:
            print(f"SKIP: cannot make {what} here ({' '.join(bad.args)}: {bad.stderr.strip()}); needs {needs}")
            sys.exit(skip())
        yield
    finally:
        sh("ip", "netns", "del", ns)


def make_security(args, folder, ids):
    """scripts/make-security FOLDER IDS: a CA of its own, and the identities and permissions of the agents IDS."""
    subprocess.run([os.path.join(args.root, "scripts", "make-security"), folder, ids], check=True, timeout=120,
                   capture_output=True)


def everyone_arrived(s, but=(), expected=None):
    """Every agent in the run arrived (but those in `but`), with no overlap; with `expected`, these are all the ids
    the run had: an agent that was never admitted fails it too."""
    st = {i: v for i, v in statuses(s).items() if i not in but}
    if expected is not None:
        check(sorted(statuses(s)) == sorted(expected), f"the run had agents {sorted(expected)}: {sorted(statuses(s))}")
    check(st and all(v == "arrived" for v in st.values()), f"every agent arrived: {st}")
    check(s["overlaps"] == 0, f"no overlap (pair-steps with overlap: {s['overlaps']})")


def test_case1(args, work):
    out = os.path.join(work, "run")
    proc = launch(args.root, args.bin, args.domain, scenario(args, "case1-swap"), out)
    check(proc.returncode == 0, f"the launcher exited {proc.returncode}")
    check("agent-1 0" in proc.stdout and "agent-2 0" in proc.stdout and "world 0" in proc.stdout,
          "the world and both agents exited 0")
    everyone_arrived(summary(out))


def compare(sim_out, dist_out, label):
    a, b = trajectories(sim_out), trajectories(dist_out)
    check(len(a) == len(b) and len(a) > 0, f"{label}: the same rows ({len(a)} in-process, {len(b)} distributed)")
    # Bit for bit: the rows hold the shortest round-trip form of each double, so equal text is equal bits.
    differ = [key for key, ra in a.items() if b.get(key) != ra]
    worst = 0.0
    for key in differ[:1000]:
        rb = b.get(key)
        worst = math.inf if rb is None else max(
            worst, max(abs(float(a[key][c]) - float(rb[c])) for c in a[key] if c not in ("status", "id", "step")))
    check(not differ, f"{label}: every row at every step is the same, bit for bit, state and every command term "
                      f"({len(differ)} rows differ, by up to {worst:.3g})")


def test_reproduces(args, work):
    """Lockstep over processes gives the in-process run bit for bit: the paper's swap, Case 5, the unknown clutter
    (re-planning in each agent process), and a knot on Case 5's road that only giving way undoes (the agents' own
    memory of who holds still, and their drawn times), where every agent must also arrive."""
    sim = os.path.join(args.bin, "world", "swirl_sim")
    knot = os.path.join(args.root, "scenarios", "findings", "case5-still-agent.yaml")
    for path in [scenario(args, n) for n in ("case1-swap", "case5-lanes", "case7-swap-unknown-clutter")] + [knot]:
        name = os.path.splitext(os.path.basename(path))[0]
        sim_out = os.path.join(work, name + "-sim")
        subprocess.run([sim, path, "--out", sim_out, "--integrator", "euler", "-q"], check=True, timeout=120)
        dist_out = os.path.join(work, name + "-dist")
        proc = launch(args.root, args.bin, args.domain, path, dist_out)
        check(proc.returncode == 0, f"{name}: the launcher exited {proc.returncode}")
        compare(sim_out, dist_out, name)
    everyone_arrived(summary(os.path.join(work, "case5-still-agent-dist")))


def test_robots_reproduce(args, work):
    """Robots and shapes over processes, on the robot wire: every scene of scenarios/robots/ in lockstep gives the
    in-process run bit for bit (pose, speed, turn rate and the model's command of every body at every step; for the
    capsule carts and the capsule unicycles, which turn, the commands made from the true shapes' nearest points),
    every agent arrives and nothing overlaps, as the world measured it and again by FCL (swirl_audit). The 64
    unicycles run in 4 agent processes of 16 (host mode)."""
    sim = os.path.join(args.bin, "world", "swirl_sim")
    for name, extra in (("double-integrators-3d", ()), ("unicycle-room", ()), ("unicycle-circle-64", ("--hosts", "4")),
                        ("carts-road", ()), ("capsule-unicycles-room", ())):
        path = os.path.join(args.root, "scenarios", "robots", name + ".yaml")
        sim_out = os.path.join(work, name + "-sim")
        subprocess.run([sim, path, "--out", sim_out, "--integrator", "euler", "-q"], check=True, timeout=120)
        dist_out = os.path.join(work, name + "-dist")
        proc = launch(args.root, args.bin, args.domain, path, dist_out, *extra)
        check(proc.returncode == 0, f"{name}: the launcher exited {proc.returncode}")
        compare(sim_out, dist_out, name)
        everyone_arrived(summary(dist_out))
        check(summary(dist_out)["overlaps"] == 0 and summary(dist_out)["obstacle_overlaps"] == 0,
              f"{name}: no two bodies overlap, and none enters an obstacle")
        fcl = subprocess.run([os.path.join(args.bin, "world", "swirl_audit"), path, dist_out], capture_output=True,
                             text=True, timeout=300)
        check(fcl.returncode == 0, f"{name}: FCL finds no collision between the true shapes ({fcl.returncode}): "
                                   f"{fcl.stdout.strip()}")
        if name == "carts-road":  # single integrators
            continue
        with open(os.path.join(dist_out, "trajectories.csv")) as f:
            header = f.readline().strip().split(",")
        check(header[-6:] == ["theta", "v", "omega", "ax", "ay", "az"], f"{name}: the record has the robot columns")


def test_robot_over_limit(args, work):
    """A robot agent that asks more than its limits allow: the world refuses those commands and names the limit,
    the robot brakes for those steps instead, the run carries on, and no recorded command breaks a limit. An agent
    started without the scenario (so on the single-integrator wire) is kept out of the run with the reason, and
    exits 3."""
    out = os.path.join(work, "run")
    name = os.path.join(args.root, "scenarios", "robots", "double-integrators-3d.yaml")
    with Processes(args.bin, args.domain, work) as ps:
        world = ps.world(name, out, "--deadline", "0.2")
        agents = [ps.agent(f"agent-{i}", "--scenario", name, "--id", str(i), *(("--fault", "over-limit") if i == 3 else ()))
                  for i in range(1, 9)]
        stray = ps.agent("stray", "--id", "50", "--start", "7,-7,0", "--goal", "7,-7,3", "--dimension", "3")
        check(exited(stray, 60) and stray.returncode == 3 and "with the world's scenario" in ps.log_of(stray),
              f"the agent without the scenario exited 3 and named the cause ({stray.returncode}): {ps.log_of(stray)[-300:]}")
        check(exited(world, 180) and world.returncode == 0, f"the world finished ({world.returncode})")
        check(all(exited(a, 30) and a.returncode == 0 for a in agents), "every agent process exited 0")
    rejected = [e for e in events(out) if e["event"] == "command_rejected"]
    check(rejected and int(rejected[0]["step"]) == 20 and
          all(e["id"] == "3" and "RobotCommandSample.actuation: acceleration beyond its limit 1" in e["detail"]
              for e in rejected),
          f"agent 3's commands from step 20 were refused, naming the limit: {[e['detail'] for e in rejected[:2]]}")
    # Refused at admission, or taken out when its command writer is discovered; if it exits before discovery
    # completes, failed once its lease has run out and the grace for a first answer is over.
    out_of_run = [e for e in events(out) if e["id"] == "50" and e["event"] in ("reject", "leave", "fail")]
    check(out_of_run and ("other wire's command topic" in out_of_run[0]["detail"] or out_of_run[0]["event"] == "fail"),
          f"the world kept the agent on the other wire out of the run: {out_of_run}")
    s = summary(out)
    everyone_arrived(s, but=(50,))
    with open(os.path.join(out, "trajectories.csv")) as f:
        rows = {int(r["step"]): r for r in csv.DictReader(f) if r["id"] == "3"}
    worst = max(math.sqrt(sum(float(r[c]) ** 2 for c in ("ax", "ay", "az"))) for r in rows.values())
    check(worst <= 1.0 * (1 + 1e-9), f"agent 3's recorded accelerations keep its limit of 1 m/s^2 ({worst:.6g})")

    def braking(k):  # no answer taken (u = 0), and the full acceleration against the way it moves
        a = [float(rows[k][c]) for c in ("ax", "ay", "az")]
        step = [float(rows[k + 1][c]) - float(rows[k][c]) for c in ("x", "y", "z")]
        return (all(float(rows[k][c]) == 0.0 for c in ("vx", "vy", "vz")) and sum(x * y for x, y in zip(a, step)) < 0
                and abs(math.sqrt(sum(x * x for x in a)) - 1.0) < 1e-9)
    check(all(braking(k) for k in range(20, 25)) and not braking(19) and not braking(25),
          "for steps 20 to 24, and only those, the world braked it as hard as it may")


def test_case7(args, work):
    out = os.path.join(work, "run")
    proc = launch(args.root, args.bin, args.domain, scenario(args, "case7-swap-unknown-clutter"), out)
    check(proc.returncode == 0, f"the launcher exited {proc.returncode}")
    check("agent-1 0" in proc.stdout and "agent-2 0" in proc.stdout, "both agent processes exited 0")
    s = summary(out)
    everyone_arrived(s)
    check(s["obstacle_overlaps"] == 0, f"no contact with an obstacle ({s['obstacle_overlaps']})")
    replans = {a["id"]: a["replans"] for a in s["agents"]}
    check(all(r >= 1 for r in replans.values()), f"each agent process re-planned from its own sensing: {replans}")


def test_case5(args, work):
    out = os.path.join(work, "run")
    proc = launch(args.root, args.bin, args.domain, scenario(args, "case5-lanes"), out)
    check(proc.returncode == 0, f"the launcher exited {proc.returncode}")
    check(proc.stdout.count(" 0,") + proc.stdout.count(" 0\n") >= 9, "all nine processes exited 0")
    s = summary(out)
    everyone_arrived(s)
    y = {a["id"]: a["final_position"][1] for a in s["agents"]}
    check(all(y[i] > 0 for i in (1, 2, 3, 4)) and all(y[i] < 0 for i in (5, 6, 7, 8)), f"two lanes: {y}")


def test_case5_kills(args, work, schedules=3, seed=5):
    """Case 5 as nine processes, with one agent killed (SIGKILL) at a seeded random time, three times: the dead
    agent is noticed, nothing overlaps, and every survivor gets past its body and arrives."""
    import random
    rng = random.Random(seed)
    for k in range(schedules):
        victim, t = rng.randint(1, 8), round(rng.uniform(1.0, 10.0), 2)
        out = os.path.join(work, f"kill-{k}")
        proc = launch(args.root, args.bin, args.domain, scenario(args, "case5-lanes"), out, f"--kill={victim}@{t}")
        check(proc.returncode == 0, f"kill {victim}@{t}: the launcher exited {proc.returncode}")
        s = summary(out)
        st = statuses(s)
        check(st.get(victim) == "failed", f"kill {victim}@{t}: the victim was noticed and is failed ({st.get(victim)})")
        check(s["overlaps"] == 0 and s["obstacle_overlaps"] == 0,
              f"kill {victim}@{t}: no overlap ({s['overlaps']} agent, {s['obstacle_overlaps']} obstacle pair-steps)")
        check(all(v == "arrived" for i, v in st.items() if i != victim),
              f"kill {victim}@{t}: every survivor arrived: {st}")


def circle8_until(args, ps, out, t, extra=()):
    """Starts the world and the eight agents of circle-8 (each with the flags `extra`), and waits until the run
    reaches time t."""
    name = scenario(args, "circle-8")
    world = ps.world(name, out, *extra)
    agents = {i: ps.agent(f"agent-{i}", "--scenario", name, "--id", str(i), *extra) for i in range(8)}
    if not wait_for(lambda: sim_time(out) >= t, 60, f"the run to reach t = {t} s"):
        return None, agents
    return world, agents


def the_rest_finish(world, agents, but):
    """The world completes the run and exits 0, and so does every agent but `but`."""
    check(exited(world, 120) and world.returncode == 0, f"the world finished and exited {world.returncode}")
    for i, p in agents.items():
        if i != but:
            check(exited(p, 10) and p.returncode == 0, f"agent {i} exited {p.returncode}")


def test_silent_agent(args, work):
    """The rule for a one-sided match (docs/reliability.md). Agent 2 of Case 1 writes its first commands where no
    world reads them (--fault unmatched-command-writer), so the world hears nothing while agent 2 hears the world.
    The world re-makes agent 2's sensing writer; agent 2 sees the new writer and re-makes its command writer; the
    run completes with both arrived. Then a hung agent 2 (--fault hung: after 20 answers it reads and never
    answers, its participant alive) gets three re-made writers and is taken for failed, and agent 1 still arrives.
    Agent 1, which answers, is never touched, though it waits for agent 2 at every step."""
    name = scenario(args, "case1-swap")
    for fault in ("unmatched-command-writer", "hung"):
        out = os.path.join(work, fault)
        with Processes(args.bin, args.domain, os.path.join(work, fault + "-logs")) as ps:
            # A failed body is removed: the hung agent 2 never leaves its start, which is agent 1's goal.
            # The silence that counts is rematch-after and two leases: 1 s here (world and agents use one lease).
            world = ps.world(name, out, "--start-timeout", "3", "--rematch-after", "1", "--deadline", "0.2",
                             "--failed", "remove", "--liveliness", "0.5")
            a1 = ps.agent("agent-1", "--scenario", name, "--id", "1", "--liveliness", "0.5")
            a2 = ps.agent("agent-2", "--scenario", name, "--id", "2", "--fault", fault, "--liveliness", "0.5")
            check(exited(world, 120), f"{fault}: the world finished")
            check(world.returncode == 0, f"{fault}: the world exited {world.returncode}")
            check(exited(a1, 10) and a1.returncode == 0, f"{fault}: agent 1 exited {a1.returncode}")
            exited(a2, 10)
            world_log, a2_log = ps.log_of(world), ps.log_of(a2)
        rematches = [e for e in events(out) if e["event"] == "rematch"]
        check(rematches and all(e["id"] == "2" for e in rematches),
              f"{fault}: only agent 2 had its sensing writer re-made ({[(e['id'], e['detail']) for e in rematches]})")
        check("sensing writer re-made (1 of 3)" in world_log, f"{fault}: the world said why")
        s = summary(out)
        if fault == "unmatched-command-writer":
            check(len(rematches) == 1, f"{fault}: one re-made writer was enough ({len(rematches)})")
            check("command writer re-made" in a2_log, f"{fault}: agent 2 re-made its command writer")
            check(a2.returncode == 0, f"{fault}: agent 2 exited {a2.returncode}")
            everyone_arrived(s)
        else:
            check(len(rematches) == 3, f"{fault}: three re-made writers before giving up ({len(rematches)})")
            fails = [e for e in events(out) if e["event"] == "fail" and e["id"] == "2"]
            check(fails and "re-made sensing writers" in fails[0]["detail"],
                  f"{fault}: agent 2 was taken for failed, saying why ({[e['detail'] for e in fails]})")
            st = statuses(s)
            check(st[2] == "failed" and st[1] == "arrived", f"{fault}: agent 2 failed and agent 1 arrived ({st})")


def test_lapse_before_start(args, work):
    """A lease that runs out before the first step (docs/reliability.md). Agent 2 of Case 1 announces itself, then
    is stopped (SIGSTOP) for three of its 1 s leases while the world waits for agent 1, as a starved process is in
    a start-up storm. It runs again before the start: the world must not fail it, and both arrive. Then the same
    with agent 2 killed (SIGKILL) instead: the world must take it for failed once its grace (the start timeout,
    8 s) is over, and agent 1 arrives at a goal that agent 2's removed body no longer blocks."""
    name = scenario(args, "case1-swap")
    for fault in ("stopped", "killed"):
        out = os.path.join(work, fault)
        with Processes(args.bin, args.domain, os.path.join(work, fault + "-logs")) as ps:
            world = ps.world(name, out, "--start-timeout", "8", "--liveliness", "1", "--failed", "remove")
            a2 = ps.agent("agent-2", "--scenario", name, "--id", "2", "--liveliness", "1")
            if not wait_for(lambda: any(e["event"] == "join" and e["id"] == "2" for e in events(out)), 30,
                            f"{fault}: agent 2 to join"):
                return
            # Only a matched writer can be lost: the world's command reader matches agent 2's command writer in the
            # discovery that follows the join, a few announcement periods (a quarter lease each) later.
            time.sleep(1.5)
            if fault == "stopped":
                os.killpg(a2.pid, signal.SIGSTOP)
                # Three leases without a sign of life: the world's reader must have seen the lapse.
                time.sleep(3.0)
                os.killpg(a2.pid, signal.SIGCONT)
            else:
                os.killpg(a2.pid, signal.SIGKILL)
                a2.wait()
                time.sleep(3.0)
            started = time.monotonic()
            a1 = ps.agent("agent-1", "--scenario", name, "--id", "1", "--liveliness", "1")
            check(exited(world, 120), f"{fault}: the world finished")
            elapsed = time.monotonic() - started
            check(world.returncode == 0, f"{fault}: the world exited {world.returncode}")
            check(exited(a1, 10) and a1.returncode == 0, f"{fault}: agent 1 exited {a1.returncode}")
            exited(a2, 10)
        ev = events(out)
        fails = [e["detail"] for e in ev if e["event"] == "fail" and e["id"] == "2"]
        st = statuses(summary(out))
        if fault == "stopped":
            lapses = [e for e in ev if e["event"] == "lapse" and e["id"] == "2"]
            check(lapses, f"{fault}: the world saw agent 2's lease run out ({len(lapses)} lapse event)")
            check(not fails, f"{fault}: agent 2 was not taken for failed ({fails})")
            check(a2.returncode == 0, f"{fault}: agent 2 exited {a2.returncode}")
            everyone_arrived(summary(out))
        else:
            check(len(fails) == 1 and "no answer within 8 s" in fails[0],
                  f"{fault}: agent 2 was taken for failed, saying why ({fails})")
            check(st[2] == "failed" and st[1] == "arrived", f"{fault}: agent 2 failed and agent 1 arrived ({st})")
            # Its grace began at the loss, before agent 1 started: the dead agent holds the run up for its grace only.
            check(elapsed < 8 + 13.4 + 5, f"{fault}: the run took {elapsed:.1f} s after agent 1 started "
                  "(the grace, Case 1's 13.4 s and 5 s of slack)")


def test_kill(args, work):
    """kill -9 of one agent is noticed within 2 s, with simple discovery and through a Discovery Server (where the
    world learns of the death from the server), and its body stays frozen where it died."""
    port = 11811 + args.domain
    for how, extra in (("simple discovery", ()), ("Discovery Server", ("--discovery-server", f"127.0.0.1:{port}"))):
        tag = how.split()[0].lower()
        out = os.path.join(work, "run-" + tag)
        with Processes(args.bin, args.domain, os.path.join(work, tag)) as ps:
            if extra:
                ps.start("discovery-server", ["fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", str(port)])
            world, agents = circle8_until(args, ps, out, 4.0, extra)
            if world is None:
                return
            os.killpg(agents[3].pid, signal.SIGKILL)
            killed_at = time.monotonic()
            noticed = wait_for(lambda: any(e["event"] == "fail" and e["id"] == "3" for e in events(out)), 10,
                               f"{how}: the world to notice the kill")
            latency = time.monotonic() - killed_at
            check(noticed and latency < 2.0, f"{how}: kill -9 of agent 3 noticed after {latency:.2f} s (< 2 s)")
            the_rest_finish(world, agents, but=3)
        s = summary(out)
        check(statuses(s)[3] == "failed", f"{how}: agent 3 is failed ({statuses(s)[3]})")
        everyone_arrived(s, but=(3,))
        rows = trajectories(out)
        fail_step = int(next(e["step"] for e in events(out) if e["event"] == "fail" and e["id"] == "3"))
        frozen = [rows[k] for k in sorted(rows) if k[1] == 3 and k[0] >= fail_step]
        check(len(frozen) > 10 and len({(r["x"], r["y"]) for r in frozen}) == 1,
              f"{how}: agent 3's body stays frozen where it died for the {len(frozen)} steps after")
        check(s["min_separation"] > 0, f"{how}: the others keep clear of it: min separation {s['min_separation']:.3f} m")


def test_freeze(args, work):
    """SIGSTOP an agent for 3 s: the lockstep deadline keeps the others moving, the frozen agent holds still,
    and after SIGCONT it catches up, counted once. Its lease (5 s) is longer than the freeze, so it is not
    taken for dead."""
    out = os.path.join(work, "run")
    name = scenario(args, "circle-8")
    with Processes(args.bin, args.domain, work) as ps:
        world = ps.world(name, out, "--deadline", "0.05", "--liveliness", "5")  # one lease on both sides
        agents = {i: ps.agent(f"agent-{i}", "--scenario", name, "--id", str(i), "--liveliness", "5")
                  for i in range(8)}
        if not wait_for(lambda: sim_time(out) >= 2.0, 60, "the run to reach t = 2 s"):
            return
        os.killpg(agents[4].pid, signal.SIGSTOP)
        stopped_at, wall = sim_time(out), time.monotonic()
        time.sleep(3.0)
        resumed_at = sim_time(out)
        wall = time.monotonic() - wall
        os.killpg(agents[4].pid, signal.SIGCONT)
        the_rest_finish(world, agents, but=None)
    rows = trajectories(out)
    # Judged by steps, not by sim time against the wall: while agent 4 is stopped, each step waits the whole
    # deadline (0.05 s) for it, so the world makes at most wall / 0.05 steps, and it makes some.
    stepped = len({k[0] for k in rows if stopped_at < float(rows[k]["time"]) <= resumed_at})
    check(10 <= stepped <= wall / 0.05 + 2,
          f"the others moved on while agent 4 was stopped, each step waiting out the deadline: {stepped} steps in "
          f"{wall:.2f} s (at most {wall / 0.05 + 2:.0f})")
    held = [rows[k] for k in sorted(rows) if k[1] == 4 and stopped_at + 0.3 <= float(rows[k]["time"]) <= resumed_at - 0.1]
    check(len(held) > 10 and len({(r["x"], r["y"]) for r in held}) == 1,
          f"agent 4 held still while stopped ({len(held)} steps at one place)")
    s = summary(out)
    everyone_arrived(s)
    ev = events(out)
    check(not any(e["event"] == "fail" for e in ev), "nobody was taken for dead")
    check(sum(1 for e in ev if e["id"] == "4" and e["event"] == "admit") == 1 and
          sum(1 for a in s["agents"] if a["id"] == 4) == 1, "agent 4 was admitted once and is counted once")


def test_lossy(args, work, percent):
    """A run inside a network namespace whose loopback drops `percent` % of UDP packets at random (nftables'
    numgen; tc netem is not available in every kernel). Every packet of every process goes through it."""
    ns = f"swirl-loss{args.domain}"
    loss = [["nft", "add", "table", "inet", "swirl_loss"],
            ["nft", "add chain inet swirl_loss out { type filter hook output priority 0; }"],
            ["nft", "add", "rule", "inet", "swirl_loss", "out", "meta", "l4proto", "udp", "numgen", "random", "mod",
             "100", "<", str(percent), "counter", "drop"]]
    with loopback_namespace(ns, *loss, what=f"a network namespace with {percent} % packet loss",
                            needs="root, iproute2 and nftables"):
        out = os.path.join(work, "run")
        cmd = ["ip", "netns", "exec", ns, sys.executable, os.path.join(args.root, "scripts", "launch"),
               os.path.join(args.root, "tests", "process", "lossy-scene.yaml"), "--out", out, "--domain",
               str(args.domain), "--bin", args.bin, "--quiet", "--timeout", "240"]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        print(proc.stdout[-2000:], proc.stderr[-2000:])
        ruleset = sh("ip", "netns", "exec", ns, "nft", "list", "ruleset").stdout
        dropped = re.search(r"counter packets (\d+)", ruleset)
        dropped = int(dropped.group(1)) if dropped else 0
        check(dropped > 100, f"the network really lost packets: {dropped} dropped")
        check(proc.returncode == 0, f"the launcher exited {proc.returncode}")
        s = summary(out)
        everyone_arrived(s)
        contacts = [e for e in events(out) if e["event"] == "contact"]
        check(not contacts, f"no contact ({len(contacts)} contact events)")
        # Lockstep with re-sends loses nothing: the run is the in-process run, step for step.
        sim_out = os.path.join(work, "sim")
        subprocess.run([os.path.join(args.bin, "world", "swirl_sim"),
                        os.path.join(args.root, "tests", "process", "lossy-scene.yaml"), "--out", sim_out,
                        "--integrator", "euler", "-q"], check=True, timeout=120)
        compare(sim_out, out, f"{percent} % loss")


def test_multi_host(args, work):
    """Across hosts: the world and a Discovery Server in one network namespace, the agents in two others (four in
    one agent host, four as single processes), joined only by veth links to a bridge in a fourth. They talk over
    UDP through the Discovery Server, never over loopback or shared memory. Case 5 completes, and in lockstep it is
    the in-process run step for step."""
    d = args.domain
    spaces = {"world": f"swirl-w{d}", "a1": f"swirl-a{d}", "a2": f"swirl-b{d}"}
    bridge = f"swirl-br{d}"
    subnet = f"10.77.{d % 250}"
    address = {"world": f"{subnet}.1", "a1": f"{subnet}.2", "a2": f"{subnet}.3"}

    def remove():
        for ns in [bridge, *spaces.values()]:
            sh("ip", "netns", "del", ns)

    remove()
    try:
        steps = [sh("ip", "netns", "add", ns) for ns in [bridge, *spaces.values()]]
        steps += [sh("ip", "-n", bridge, "link", "add", "br0", "type", "bridge"),
                  sh("ip", "-n", bridge, "link", "set", "br0", "up")]
        for k, (role, ns) in enumerate(spaces.items()):
            steps += [sh("ip", "link", "add", "v0", "netns", ns, "type", "veth", "peer", "name", f"p{k}", "netns", bridge),
                      sh("ip", "-n", bridge, "link", "set", f"p{k}", "master", "br0"),
                      sh("ip", "-n", bridge, "link", "set", f"p{k}", "up"),
                      sh("ip", "-n", ns, "addr", "add", f"{address[role]}/24", "dev", "v0"),
                      sh("ip", "-n", ns, "link", "set", "v0", "up"),
                      sh("ip", "-n", ns, "link", "set", "lo", "up")]
        bad = next((r for r in steps if r.returncode != 0), None)
        if bad is not None:
            print(f"SKIP: cannot make network namespaces joined by veth here ({' '.join(bad.args)}: "
                  f"{bad.stderr.strip()}); needs root and iproute2")
            sys.exit(skip())
        for role, ns in spaces.items():
            links = sorted(line.split(":")[1].strip().split("@")[0] for line in sh("ip", "-n", ns, "-o", "link").stdout.splitlines())
            check(links == ["lo", "v0"], f"the {role} namespace has only its loopback and its veth link: {links}")
        scene = scenario(args, "case5-lanes")
        server = f"{address['world']}:11811"
        out = os.path.join(work, "run")

        def inside(role, *cmd):
            return ["ip", "netns", "exec", spaces[role], *cmd]

        with Processes(args.bin, args.domain, work) as ps:
            ps.start("discovery-server", inside("world", "fastdds", "discovery", "-i", "0", "-l", address["world"],
                                                "-p", "11811"))
            world = ps.start("world", inside("world", os.path.join(args.bin, "world", "swirl_world"), scene, "--out",
                                             out, "--domain", str(d), "--discovery-server", server))
            agent = os.path.join(args.bin, "agent", "swirl_agent")
            agents = [ps.start("host-1-4", inside("a1", agent, "-s", scene, "--ids", "1-4", "--domain", str(d),
                                                  "--discovery-server", server))]
            for i in range(5, 9):
                agents.append(ps.start(f"agent-{i}", inside("a2", agent, "-s", scene, "--id", str(i), "--domain",
                                                            str(d), "--discovery-server", server)))
            check(exited(world, 180) and world.returncode == 0, f"the world finished and exited {world.returncode}")
            for a in agents:
                check(exited(a, 20) and a.returncode == 0, f"{a.name} exited {a.returncode}")
        everyone_arrived(summary(out))
        sim_out = os.path.join(work, "sim")
        subprocess.run([os.path.join(args.bin, "world", "swirl_sim"), scene, "--out", sim_out, "--integrator", "euler",
                        "-q"], check=True, timeout=120)
        compare(sim_out, out, "Case 5 across three network namespaces")
    finally:
        remove()


def stalled_at_end(ev):
    """The agents whose last stall had not ended (no unstall, arrival or deadlock after it) when the run ended."""
    open_stalls = set()
    for e in ev:
        if e["event"] == "stall":
            open_stalls.add(int(e["id"]))
        elif e["event"] in ("unstall", "arrive", "deadlock"):
            open_stalls.discard(int(e["id"]))
    return open_stalls


def test_kills(args, work, agents=50, kills=10, seed=7):
    """kill -9 `kills` of `agents` agent processes at seeded random times: the world keeps stepping, each dead
    agent is noticed, and every survivor arrives or is reported deadlocked with the reason. Nothing hangs.
    51 processes share two cores here, so the step is 0.05 s and the lease 3 s (the same on both sides), which
    keeps a starved but living agent from being taken for dead."""
    import random
    scene = os.path.join(work, "swaps.yaml")
    subprocess.run([os.path.join(args.bin, "world", "swirl_scenario"), "generate", "swaps", "--agents", str(agents),
                    "--seed", "3", "--dt", "0.05", "-o", scene], check=True, timeout=60, capture_output=True)
    rng = random.Random(seed)
    victims = sorted(rng.sample(range(1, agents + 1), kills))
    times = {v: round(rng.uniform(1.0, 6.0), 2) for v in victims}
    out = os.path.join(work, "run")
    proc = launch(args.root, args.bin, args.domain, scene, out, *[f"--kill={v}@{t}" for v, t in times.items()],
                  "--world-arg=--liveliness=3", "--agent-arg=--liveliness=3", timeout=280)
    check(proc.returncode == 0, f"the run completed (launcher exit {proc.returncode}); killed {times}")
    s = summary(out)
    st = statuses(s)
    ev = events(out)
    for v in victims:
        check(st.get(v) == "failed" and any(e["event"] == "fail" and e["id"] == str(v) for e in ev),
              f"agent {v}, killed at t = {times[v]} s, was noticed and is failed ({st.get(v)})")
    reasons = {int(e["id"]): e["detail"] for e in ev if e["event"] == "deadlock"}
    stalled = stalled_at_end(ev)
    survivors = {i: v for i, v in st.items() if i not in victims}
    check(all(v == "arrived" or (v == "deadlocked" and reasons.get(i)) or (v == "active" and i in stalled)
              for i, v in survivors.items()),
          f"every survivor arrived, or is deadlocked with a reason, or is reported stalled: {survivors} {reasons}")
    # A survivor that did not arrive is stuck at a dead body lying on or near its goal (pairs trade places, and a
    # victim killed early lies near its partner's goal).
    agents_by_id = {a["id"]: a for a in s["agents"]}
    for i, v in survivors.items():
        if v == "arrived":
            continue
        a = agents_by_id[i]
        blockers = [d for d in victims if math.dist(agents_by_id[d]["final_position"], a["goal"]) <
                    a["radius"] + agents_by_id[d]["radius"] + 2 * a["sensing_range"]]
        check(bool(blockers), f"{v} agent {i} is blocked by the dead body of agent(s) {blockers} at its goal")
    check(not [e for e in ev if e["event"] == "fail" and int(e["id"]) not in victims],
          "no survivor was taken for dead")


def test_agent_host(args, work):
    """Host mode: 60 agents in swirl_agent --ids processes. In lockstep the run reproduces the in-process run step
    for step; kill -9 of one host fails all of its agents, and only those, and the others carry on."""
    scene = os.path.join(work, "swaps-60.yaml")
    subprocess.run([os.path.join(args.bin, "world", "swirl_scenario"), "generate", "swaps", "--agents", "60",
                    "--seed", "1", "--dt", "0.05", "-o", scene], check=True, timeout=60, capture_output=True)
    sim_out = os.path.join(work, "sim")
    subprocess.run([os.path.join(args.bin, "world", "swirl_sim"), scene, "--out", sim_out, "--integrator", "euler",
                    "-q"], check=True, timeout=120)
    out = os.path.join(work, "two-hosts")
    proc = launch(args.root, args.bin, args.domain, scene, out, "--hosts", "2", timeout=200)
    check(proc.returncode == 0 and "host-1 0, host-2 0, world 0" in proc.stdout,
          f"the world and the two hosts exited 0: {proc.stdout.splitlines()[-3:]}")
    everyone_arrived(summary(out))
    compare(sim_out, out, "60 agents in 2 host processes")

    out = os.path.join(work, "host-killed")
    proc = launch(args.root, args.bin, args.domain, scene, out, "--hosts", "3", "--kill", "45@5", timeout=200)
    check(proc.returncode == 0, f"the world completed the run after a host was killed (launcher exit {proc.returncode})")
    st = statuses(summary(out))
    ev = events(out)
    failed = sorted(int(e["id"]) for e in ev if e["event"] == "fail")
    check(failed == list(range(41, 61)), f"exactly the 20 agents of the killed host (41-60) failed: {failed}")
    reasons = {int(e["id"]): e["detail"] for e in ev if e["event"] == "deadlock"}
    stalled = stalled_at_end(ev)
    others = {i: v for i, v in st.items() if i <= 40}
    check(all(v == "arrived" or (v == "deadlocked" and reasons.get(i)) or (v == "active" and i in stalled)
              for i, v in others.items()),
          f"every agent of the other hosts arrived, or is deadlocked with a reason, or is reported stalled: {others}")
    check(sum(v == "arrived" for v in others.values()) >= 20,
          f"most of them arrived: {sum(v == 'arrived' for v in others.values())} of 40")


def test_leave(args, work):
    out = os.path.join(work, "run")
    with Processes(args.bin, args.domain, work) as ps:
        world, agents = circle8_until(args, ps, out, 4.0)
        if world is None:
            return
        agents[2].send_signal(signal.SIGTERM)
        check(exited(agents[2], 10) and agents[2].returncode == 0, f"agent 2 left and exited 0 ({agents[2].returncode})")
        the_rest_finish(world, agents, but=2)
    s = summary(out)
    check(statuses(s)[2] == "left", f"agent 2 is left ({statuses(s)[2]})")
    leave = [e for e in events(out) if e["event"] == "leave" and e["id"] == "2"]
    check(len(leave) == 1, "events.csv records one leave")
    refused = [e for e in events(out) if e["event"] == "command_rejected" and e["id"] == "2"]
    check(not refused and s.get("counters", {}).get("commands_refused", 0) == 0,
          f"the other copies of the leave are not refusals ({len(refused)} logged, "
          f"{s.get('counters', {}).get('commands_refused')} counted)")
    rows = trajectories(out)
    if leave:
        after = [k for k in rows if k[1] == 2 and k[0] > int(leave[0]["step"])]
        check(not after, "its body is gone from the world after it left")
    everyone_arrived(s, but=(2,))


def test_world_killed(args, work):
    out = os.path.join(work, "run")
    with Processes(args.bin, args.domain, work) as ps:
        world, agents = circle8_until(args, ps, out, 2.0)
        if world is None:
            return
        wait_for(lambda: os.path.exists(os.path.join(out, "summary.json")), 10, "a first summary")
        killed_at = time.time()
        os.killpg(world.pid, signal.SIGKILL)
        world.wait()
    age = killed_at - os.path.getmtime(os.path.join(out, "summary.json"))
    check(age <= 1.5, f"the summary left behind was written {age:.2f} s before the kill (it is rewritten every second)")
    s = summary(out)
    check(s["complete"] is False, "the summary left behind says the run did not complete")
    with open(os.path.join(out, "trajectories.csv")) as f:
        lines = f.read().split("\n")
    header = lines[0].split(",")
    rows = [line for line in lines[1:] if line]
    complete = [r for r in rows if len(r.split(",")) == len(header)]
    check(len(rows) - len(complete) <= 1, f"at most the last row is cut ({len(rows) - len(complete)} cut)")
    last_step = int(complete[-1].split(",")[0])
    check(0 <= last_step - s["steps"] <= 2000, f"the summary is recent: step {s['steps']}, last row step {last_step}")
    check(len(s["agents"]) == 8, "and names every agent")


def test_world_resumed(args, work):
    """kill -9 the world mid-run, then `swirl_world --resume RUN_DIR`: the agents notice, hold still and wait; the
    world resumes from its last recorded step; the agents rejoin, and the run completes as one record."""
    out = os.path.join(work, "run")
    with Processes(args.bin, args.domain, work) as ps:
        world, agents = circle8_until(args, ps, out, 3.0)
        if world is None:
            return
        os.killpg(world.pid, signal.SIGKILL)
        world.wait()
        killed_at = sim_time(out)
        check(wait_for(lambda: all("the world is silent" in ps.log_of(a) for a in agents.values()), 15,
                       "the agents to notice"), "every agent noticed that the world is gone, and waits")
        check(all(a.poll() is None for a in agents.values()), "every agent is still running")
        resumed = ps.start("world-resumed", [os.path.join(args.bin, "world", "swirl_world"), "--resume", out,
                                             "--domain", str(args.domain)])
        check(exited(resumed, 180) and resumed.returncode == 0, f"the resumed world finished ({resumed.returncode})")
        for i, a in agents.items():
            check(exited(a, 20) and a.returncode == 0, f"agent {i} exited {a.returncode}")
        check(all("the world is back" in ps.log_of(a) for a in agents.values()), "every agent saw the world come back")
    s = summary(out)
    check(s["complete"] is True, "the summary is complete")
    everyone_arrived(s)
    ev = events(out)
    resume = [e for e in ev if e["event"] == "resume"]
    check(len(resume) == 1 and abs(float(resume[0]["time"]) - killed_at) < 0.05,
          f"one resume, where the record ended (t = {killed_at:.2f} s): {[e['time'] for e in resume]}")
    seen, steps = set(), {}
    duplicates = 0
    with open(os.path.join(out, "trajectories.csv")) as f:
        for r in csv.DictReader(f):
            key = (int(r["step"]), int(r["id"]))
            duplicates += key in seen
            seen.add(key)
            steps.setdefault(key[1], []).append((key[0], float(r["x"]), float(r["y"])))
    check(duplicates == 0, f"no step is recorded twice ({duplicates})")
    gaps, jump = 0, 0.0
    for i, rows in steps.items():
        rows.sort()
        gaps += sum(1 for a, b in zip(rows, rows[1:]) if b[0] != a[0] + 1)
        jump = max(jump, max(math.hypot(b[1] - a[1], b[2] - a[2]) for a, b in zip(rows, rows[1:])))
    check(gaps == 0, f"every agent's steps follow each other without a gap ({gaps} gaps)")
    check(jump < 0.05, f"no agent jumps across the resume: largest move in one step {jump:.4f} m")


def test_run_ends_first(args, work):
    """Case 1 with a run too short to arrive (duration 2 s): the world completes the run and exits 0, and each
    agent, told the run is over without having arrived, exits 4 (docs/interface.md)."""
    with open(scenario(args, "case1-swap")) as f:
        text = f.read()
    short = os.path.join(work, "case1-short.yaml")
    with open(short, "w") as f:
        f.write(text.replace("duration: 40", "duration: 2"))
    out = os.path.join(work, "run")
    with Processes(args.bin, args.domain, work) as ps:
        world = ps.world(short, out)
        agents = {i: ps.agent(f"agent-{i}", "--scenario", short, "--id", str(i)) for i in (1, 2)}
        check(exited(world, 120) and world.returncode == 0, f"the world finished and exited {world.returncode}")
        for i, p in agents.items():
            check(exited(p, 20) and p.returncode == 4, f"agent {i}, not arrived when the run ended, exited "
                                                       f"{p.returncode} (4 expected)")
    s = summary(out)
    check(s["complete"] is True and abs(s["time"] - 2.0) < 0.01, f"the run ended at t = {s['time']} s, complete")
    check(all(v == "active" for v in statuses(s).values()), f"neither agent arrived: {statuses(s)}")


def test_nobody_comes(args, work):
    """No agent announces itself: after --start-timeout the world ends, with exit status 1, a message, and a
    complete record with no step."""
    out = os.path.join(work, "run")
    with Processes(args.bin, args.domain, work) as ps:
        began = time.monotonic()
        world = ps.world(scenario(args, "case1-swap"), out, "--start-timeout", "3")
        ended = exited(world, 30)
        waited = time.monotonic() - began
        check(ended and world.returncode == 1, f"the world ended by itself and exited {world.returncode} (1 expected)")
        check(3.0 <= waited, f"it waited out the start timeout ({waited:.1f} s)")
        check("no agent announced" in ps.log_of(world), "its log says why")
    s = summary(out)
    check(s["complete"] is True and s["steps"] == 0 and s["agents"] == [],
          f"the record is complete, with no step and no agent (complete {s['complete']}, steps {s['steps']})")


def test_announced_differs(args, work):
    """The world owns the scenario: an agent it lists that announces other values than its entry (here agent 1 of
    Case 1 with --radius 0.8, against the scenario's 1) is rejected, exits 3, and the event says which value; the
    other agent is admitted and arrives. A refused agent does not count as come: the world waits out its start
    timeout for a right agent 1."""
    out = os.path.join(work, "run")
    name = scenario(args, "case1-swap")
    with Processes(args.bin, args.domain, work) as ps:
        world = ps.world(name, out, "--start-timeout", "5")
        odd = ps.agent("agent-1", "--scenario", name, "--id", "1", "--radius", "0.8")
        other = ps.agent("agent-2", "--scenario", name, "--id", "2")
        check(exited(odd, 4) and odd.returncode == 3,
              f"agent 1 was rejected before the start timeout and exited {odd.returncode} (3)")
        check(world.poll() is None and not any(e["event"] == "admit" for e in events(out)),
              "the world still waits for a right agent 1")
        check(exited(world, 120) and world.returncode == 0, f"the world finished and exited {world.returncode}")
        check(exited(other, 20) and other.returncode == 0, f"agent 2 exited {other.returncode}")
    rejects = [e["detail"] for e in events(out) if e["event"] == "reject" and e["id"] == "1"]
    check(any("announced radius 0.8" in d and "the scenario gives 1" in d for d in rejects),
          f"the event says which value differs: {rejects[:1]}")
    check(statuses(summary(out)).get(2) == "arrived", f"agent 2 arrived: {statuses(summary(out))}")
    check(any(e["event"] == "absent" and e["id"] == "1" for e in events(out)),
          "when the run starts without it, agent 1 is noted absent")


def test_add(args, work):
    out = os.path.join(work, "run")
    proc = launch(args.root, args.bin, args.domain, scenario(args, "circle-8"), out, "--add", "20:-10,-10:10,10@3",
                  "--add", "{id: 21, start: [10, -10], goal: [-10, 10], radius: 0.8}@5")
    check(proc.returncode == 0, f"the launcher exited {proc.returncode}")
    check("agent-20 0" in proc.stdout and "agent-21 0" in proc.stdout, "the added agents exited 0")
    ev = events(out)
    for i, t in (("20", 3.0), ("21", 5.0)):
        admit = [e for e in ev if e["event"] == "admit" and e["id"] == i]
        check(bool(admit) and float(admit[0]["time"]) >= t,
              f"agent {i} was admitted mid-run at t = {admit[0]['time'] if admit else '?'} s")
    s = summary(out)
    check(len(s["agents"]) == 10, f"ten agents in the summary ({len(s['agents'])})")
    everyone_arrived(s)


def test_crash_before_admission(args, work):
    """An agent process that crashes while it joins (SIGSEGV before the world heard it, as a DDS library can) is
    started again by the launcher, which says so, and the run has both agents, who arrive. The same crash once the
    agent is in the run is not started again: the world marks it failed."""
    # A bin directory whose swirl_agent is the real one, except that agent 1's first start dies of SIGSEGV.
    bin_dir = os.path.join(work, "bin")
    os.makedirs(os.path.join(bin_dir, "agent"))
    os.symlink(os.path.join(os.path.abspath(args.bin), "world"), os.path.join(bin_dir, "world"))
    marker = os.path.join(work, "agent-1-crashed")
    wrapper = os.path.join(bin_dir, "agent", "swirl_agent")
    with open(wrapper, "w") as f:
        f.write("#!/bin/sh\n"
                f'case " $* " in *" --id 1 "*) [ -e {marker} ] || {{ touch {marker}; kill -SEGV $$; }} ;; esac\n'
                f'exec {os.path.join(os.path.abspath(args.bin), "agent", "swirl_agent")} "$@"\n')
    os.chmod(wrapper, 0o755)
    out = os.path.join(work, "run")
    proc = launch(args.root, bin_dir, args.domain, scenario(args, "case1-swap"), out)
    check(os.path.exists(marker), "agent 1's first start crashed")
    check("agent-1 died of signal 11 before the world heard it: started again (1 of 3)" in proc.stdout,
          "the launcher says it started agent 1 again")
    check("agent-1 -11 then 0" in proc.stdout and "agent-2 0" in proc.stdout, "the exit statuses list both tries")
    check(proc.returncode == 0, f"the launcher exited {proc.returncode}")
    everyone_arrived(summary(out), expected=[1, 2])
    # The same crash once agent 1 is in the run: a fault the world notices, not a start to try again.
    out = os.path.join(work, "crashed-in-the-run")
    launcher = running_launcher(args, "case1-swap", out, "--quiet")
    try:
        agent_1 = [pid for pid, _ in swirl_processes(args.domain)
                   if b"--id\x001\x00" in (open(f"/proc/{pid}/cmdline", "rb").read() + b"\x00")]
        check(len(agent_1) == 1, f"agent 1's process found ({agent_1})")
        os.kill(agent_1[0], signal.SIGSEGV)
        check(exited(launcher, 120), "the run ends")
        stdout = launcher.stdout.read()
    finally:
        if launcher.poll() is None:
            launcher.kill()
    print(stdout[-2000:])
    check("started again" not in stdout and "agent-1 -11," in stdout, "an agent that crashed in the run is not "
                                                                      "started again")
    check(statuses(summary(out)).get(1) == "failed", f"the world marked it failed: {statuses(summary(out))}")


def test_agent_first(args, work):
    out = os.path.join(work, "run")
    name = scenario(args, "case1-swap")
    with Processes(args.bin, args.domain, work) as ps:
        a1 = ps.agent("agent-1", "--scenario", name, "--id", "1")
        a2 = ps.agent("agent-2", "--scenario", name, "--id", "2")
        time.sleep(3.0)  # the scenario under test: agents up 3 s before the world
        check(a1.poll() is None and a2.poll() is None, "the agents wait for the world")
        world = ps.world(name, out)
        check(exited(world, 120) and world.returncode == 0, f"the world finished ({world.returncode})")
        check(exited(a1, 10) and a1.returncode == 0 and exited(a2, 10) and a2.returncode == 0,
              f"both agents exited 0 ({a1.returncode}, {a2.returncode})")
    everyone_arrived(summary(out))


def test_rejections(args, work, duplicate):
    """A start that overlaps agent 5, or agent 5's id again, is refused. The second intruder with the duplicate id
    announces only once sensing for id 5 has reached it (--fault sensing-first, the order a busy host can give): that
    sensing is the admitted agent's, and the intruder must still be refused."""
    # Case 6: D5 holds its place at (3, 0) until D8 comes by, long after the intruders have asked to join.
    out = os.path.join(work, "run")
    name = scenario(args, "case6-circulation")
    with Processes(args.bin, args.domain, work) as ps:
        world = ps.world(name, out)
        agents = [ps.agent(f"agent-{i}", "--scenario", name, "--id", str(i)) for i in range(1, 9)]
        wait_for(lambda: sum(e["event"] == "admit" for e in events(out)) >= 8, 30, "all agents admitted")
        if duplicate:
            intruders = [("intruder", ["--id", "5"]), ("intruder-sensing-first", ["--id", "5", "--fault", "sensing-first"])]
            want = "duplicate id 5"
        else:
            intruders = [("intruder", ["--id", "9", "--start", "3.5,0.5", "--goal", "9,-8"])]
            want = "start overlaps agent 5"
        # All at once, while agent 5 still moves (the world senses only agents that move).
        started = [(label, ps.agent(label, "--scenario", name, *flags)) for label, flags in intruders]
        for label, extra in started:
            check(exited(extra, 30), f"{label}: the refused agent exits")
            log = ps.log_of(extra)
            check(extra.returncode == 3, f"{label}: with status 3 ({extra.returncode})")
            check(want in log, f"{label}: and says why: {log.strip()}")
        refusals = sum(e["event"] == "reject" and want in e["detail"] for e in events(out))
        check(refusals == len(intruders), f"events.csv records every refusal ({refusals} of {len(intruders)})")
        check(exited(world, 120) and world.returncode == 0, "the run completes")
        check(all(exited(a, 10) and a.returncode == 0 for a in agents), "every admitted agent exited 0")
    s = summary(out)
    live = {a["id"]: a["status"] for a in s["agents"] if a["status"] != "rejected"}
    check(sorted(live) == list(range(1, 9)) and all(v == "arrived" for v in live.values()),
          f"the admitted agents arrived: {live}")


def test_refused_while_waiting(args, work):
    """An agent whose entry differs from the world's scenario (started without it), while the run still waits for its
    agents: it is refused and told why at once, not after --start-timeout; the scenario's agents then join and the
    run completes."""
    out = os.path.join(work, "run")
    name = scenario(args, "case1-swap")
    with Processes(args.bin, args.domain, work) as ps:
        world = ps.world(name, out, "--start-timeout", "60")
        began = time.monotonic()
        stray = ps.agent("stray", "--id", "1", "--start", "0,0", "--goal", "1,1")
        check(exited(stray, 50), "the stray agent exits")
        waited = time.monotonic() - began
        check(stray.returncode == 3, f"with status 3 ({stray.returncode})")
        check(waited < 10, f"long before the start timeout of 60 s ({waited:.1f} s)")
        check("rejected by the world: announced" in ps.log_of(stray), f"and says why: {ps.log_of(stray).strip()}")
        refusals = [e for e in events(out) if e["event"] == "reject" and e["id"] == "1"]
        check(len(refusals) == 1, f"events.csv records the refusal ({len(refusals)})")
        agents = [ps.agent(f"agent-{i}", "--scenario", name, "--id", str(i)) for i in (1, 2)]
        check(exited(world, 120) and world.returncode == 0, f"the run completes ({world.returncode})")
        check(all(exited(a, 10) and a.returncode == 0 for a in agents), "both agents exited 0")
    s = summary(out)
    live = {a["id"]: a["status"] for a in s["agents"] if a["status"] != "rejected"}
    check(live == {1: "arrived", 2: "arrived"}, f"the scenario's agents arrived: {live}")


def test_rogue(args, work):
    out = os.path.join(work, "run")
    name = scenario(args, "case5-lanes")
    rogue = os.path.join(args.bin, "tests", "swirl_rogue")
    with Processes(args.bin, args.domain, work) as ps:
        world = ps.world(name, out)
        for i in range(1, 9):
            ps.agent(f"agent-{i}", "--scenario", name, "--id", str(i))
        wait_for(lambda: sim_time(out) >= 0.5, 60, "the run to start")
        r = ps.start("rogue", [rogue, "--domain", str(args.domain), "--victim", "3", "--duration", "3"])
        # A forger with agent 3's real incarnation: only the sending participant tells its commands from agent 3's.
        # It starts with the rogue, while agent 3 is surely still in the run (and its announcement still readable).
        f = ps.start("forger", [rogue, "--domain", str(args.domain), "--victim", "3", "--duration", "2",
                                "--forge-incarnation"])
        check(exited(r, 30) and r.returncode == 0, "the rogue participant ran")
        check(exited(f, 30) and f.returncode == 0 and "incarnation is" in ps.log_of(f),
              "the forger read agent 3's incarnation from the announce topic and ran")
        check(exited(world, 180) and world.returncode == 0, f"the world finished ({world.returncode})")
    rejected = [e["detail"] for e in events(out) if e["event"] == "command_rejected"]
    for what, needle in (("NaN", "nan"), ("Inf", "inf"), ("an absurd speed", "beyond"),
                         ("an unknown id", "no admitted agent has id 999"),
                         ("another agent's id", "another process than the admitted agent 3")):
        check(any(needle in d for d in rejected), f"a command with {what} was refused and logged")
    check(not any(e["event"] == "leave" for e in events(out)), "no forged leave was taken, the one with agent 3's "
                                                               "incarnation included")
    check(any("agent_id" in d and "-5" in d for d in rejected), "a command with a negative id was refused and logged")
    s = summary(out)
    counters = s.get("counters", {})
    logged = len(rejected)
    check(counters.get("commands_refused", 0) > logged >= 10,
          f"every refusal is counted ({counters.get('commands_refused')}), the first ten of each kind logged ({logged})")
    everyone_arrived(s)


def test_secure(args, work):
    """DDS Security: a secure run of Case 5 completes with all eight agents; a participant without an identity that
    puts itself in partition agent_3, and one whose certificate comes from another CA, receive nothing and cannot
    inject; agent 3's identity may not read
    the world state, may not write in agent 5's partition, and its commands for id 5 are refused."""
    sec = os.path.join(work, "sec")
    other_ca = os.path.join(work, "other-ca")
    for folder in (sec, other_ca):  # each make-security run makes its own CA
        make_security(args, folder, "1-8")
    out = os.path.join(work, "run")
    name = scenario(args, "case5-lanes")
    rogue = os.path.join(args.bin, "tests", "swirl_rogue")
    with Processes(args.bin, args.domain, work) as ps:
        world = ps.world(name, out, "--secure", sec)
        for i in range(1, 9):
            ps.agent(f"agent-{i}", "--scenario", name, "--id", str(i), "--secure", sec)
        if not wait_for(lambda: sim_time(out) >= 0.5, 60, "the secure run to start"):
            return
        # The three rogues at once, while the run goes on. The forger waits to be matched (authentication can take
        # seconds under load), and then sends for 3 s.
        forged = ps.start("agent3-forges-5", [rogue, "--domain", str(args.domain), "--secure", sec, "--identity",
                                              "agent_3", "--partition", "agent_3", "--victim", "5", "--unknown", "777",
                                              "--duration", "3", "--wait-match", "60"])
        stranger = ps.start("stranger", [rogue, "--domain", str(args.domain), "--partition", "agent_3", "--victim", "3",
                                         "--duration", "3"])
        check(exited(stranger, 30), "the participant without an identity ran")
        log = ps.log_of(stranger)
        check("received 0 world states" in log and "matched 0 reader(s)" in log,
              f"without an identity it receives nothing and reaches no reader: '{log.strip()[-120:]}'")
        foreign = ps.start("agent3-of-another-ca", [rogue, "--domain", str(args.domain), "--secure", other_ca,
                                                    "--identity", "agent_3", "--partition", "agent_3", "--victim", "3",
                                                    "--unknown", "888", "--duration", "3"])
        check(exited(foreign, 30), "the participant with another CA's certificate ran")
        log = ps.log_of(foreign)
        check("received 0 world states" in log and "matched 0 reader(s)" in log,
              f"with another CA's certificate it receives nothing and reaches no reader: '{log.strip()[-120:]}'")
        cross = ps.start("agent3-as-5", [rogue, "--domain", str(args.domain), "--secure", sec, "--identity", "agent_3",
                                         "--partition", "agent_5", "--victim", "5", "--duration", "1"])
        check(exited(cross, 30) and cross.returncode == 3 and "refused" in ps.log_of(cross),
              f"agent 3's identity may not write commands in agent 5's partition (exit {cross.returncode}): "
              f"'{ps.log_of(cross).strip()[-160:]}'")
        check(exited(forged, 90) and forged.returncode == 0 and "matched 1 reader" in ps.log_of(forged),
              f"agent 3's identity in its own partition reached the world's command reader ({forged.returncode}): "
              f"'{ps.log_of(forged).strip()[-120:]}'")
        log = ps.log_of(forged)
        check("may not read the world state" in log and "received 0 world states" in log,
              f"agent 3's identity may not read swirl/world_state, and received none: '{log.strip()[-200:]}'")
        check(exited(world, 180) and world.returncode == 0, f"the secure world finished ({world.returncode})")
    rejected = [e for e in events(out) if e["event"] == "command_rejected"]
    check(any(e["id"] == "5" and "another process than the admitted agent 5" in e["detail"] for e in rejected),
          "agent 3's commands for id 5 were refused as another process's")
    check(not any("999" in e["detail"] or "888" in e["detail"] for e in rejected),
          "nothing of the participants without an identity or with another CA's reached the world (no command for id "
          "999 or 888 was even seen)")
    check(not any(e["id"] == "3" for e in rejected),
          "no command for agent 3 reached the world from the stranger or from another CA's agent 3")
    everyone_arrived(summary(out), expected=range(1, 9))


def test_secure_impersonation(args, work):
    """Agent 3's identity announces itself as agent 5, before the real agent 5 comes: the world refuses it, and the
    event log says why; then the real agent 5 (its own identity) is admitted and arrives with the others."""
    sec = os.path.join(work, "sec")
    make_security(args, sec, "1-8")
    out = os.path.join(work, "run")
    name = scenario(args, "case5-lanes")
    with Processes(args.bin, args.domain, work) as ps:
        world = ps.world(name, out, "--secure", sec, "--start-timeout", "60")
        ps.start("agent3-as-5", [os.path.join(args.bin, "tests", "swirl_rogue"), "--domain", str(args.domain),
                                 "--secure", sec, "--identity", "agent_3", "--partition", "agent_3",
                                 "--announce-as", "5", "--start", "-2", "1.3", "--victim", "5", "--duration", "30",
                                 "--wait-match", "60"])
        check(wait_for(lambda: any(e["event"] == "announce_rejected" and e["id"] == "5" for e in events(out)), 60,
                       "the impostor's announcement to be refused"), "the world refused agent 3's identity as agent 5")
        for i in range(1, 9):
            ps.agent(f"agent-{i}", "--scenario", name, "--id", str(i), "--secure", sec)
        check(exited(world, 180) and world.returncode == 0, f"the secure world finished ({world.returncode})")
    refused = [e["detail"] for e in events(out) if e["event"] == "announce_rejected" and e["id"] == "5"]
    check(any("partition agent_3" in d and "its own id" in d for d in refused),
          f"the event log says why: {refused[:1]}")
    admitted = [e for e in events(out) if e["event"] == "admit" and e["id"] == "5"]
    check(len(admitted) == 1, f"agent 5 was admitted once, as itself ({len(admitted)} admissions)")
    everyone_arrived(summary(out), expected=range(1, 9))


def test_secure_rejoin(args, work):
    """A secure agent whose first participant no world hears (a stand-in for an authentication handshake that never
    completes, --fault unheard-first-participant) makes a new participant after 10 s: it is admitted, says why in
    its log, and arrives with the other."""
    sec = os.path.join(work, "sec")
    make_security(args, sec, "1-2")
    out = os.path.join(work, "run")
    name = scenario(args, "case1-swap")
    with Processes(args.bin, args.domain, work) as ps:
        world = ps.world(name, out, "--secure", sec, "--start-timeout", "60")
        ps.agent("agent-1", "--scenario", name, "--id", "1", "--secure", sec)
        late = ps.agent("agent-2", "--scenario", name, "--id", "2", "--secure", sec,
                        "--fault", "unheard-first-participant")
        check(exited(world, 120) and world.returncode == 0, f"the secure world finished ({world.returncode})")
        check(exited(late, 30) and late.returncode == 0, f"agent 2 exited 0 ({late.returncode})")
        check("a new participant, for a new authentication handshake" in ps.log_of(late),
              f"agent 2's log says it made a new participant: '{ps.log_of(late).strip()[-200:]}'")
    joined = {e["id"]: float(e["time"]) for e in events(out) if e["event"] == "join"}
    check(sorted(joined) == ["1", "2"], f"both agents joined ({sorted(joined)})")
    everyone_arrived(summary(out), expected=[1, 2])


def test_absent_noted(args, work):
    """A listed agent that never comes: when --start-timeout passes the run starts without it, an absent event
    names it, and the agent that came arrives."""
    out = os.path.join(work, "run")
    name = scenario(args, "case1-swap")
    with Processes(args.bin, args.domain, work) as ps:
        world = ps.world(name, out, "--start-timeout", "3")
        ps.agent("agent-1", "--scenario", name, "--id", "1")
        check(exited(world, 120) and world.returncode == 0, f"the world finished ({world.returncode})")
    absent = [e for e in events(out) if e["event"] == "absent"]
    check([e["id"] for e in absent] == ["2"] and "--start-timeout" in absent[0]["detail"],
          f"one absent event, for agent 2, that says why: {absent}")
    everyone_arrived(summary(out), expected=[1])


def test_secure_on_the_wire(args, work):
    """DDS Security encrypts what goes over the wire: Case 1 runs in a network namespace of its own, once plain and
    once secure, while every frame on its loopback is captured. The bytes of a position the samples carry (agent
    1's start) are in the plain capture and nowhere in the secure one."""
    sec = os.path.join(work, "sec")
    make_security(args, sec, "1-2")
    ns = f"swirl-wire{args.domain}"
    with loopback_namespace(ns):
        captured = {}
        for mode in ("plain", "secure"):
            out = os.path.join(work, mode)
            wire = os.path.join(work, f"{mode}.bytes")
            cap = subprocess.Popen(["ip", "netns", "exec", ns, "/usr/bin/python3",
                                    os.path.join(args.root, "tests", "process", "capture_loopback.py"), wire],
                                   stdout=subprocess.PIPE, text=True)
            check(cap.stdout.readline().strip() == "capturing", f"the {mode} capture started")
            cmd = ["ip", "netns", "exec", ns, sys.executable, os.path.join(args.root, "scripts", "launch"),
                   scenario(args, "case1-swap"), "--out", out, "--bin", args.bin, "--domain", str(args.domain),
                   "--quiet"] + (["--secure", sec] if mode == "secure" else [])
            proc = subprocess.run(cmd, capture_output=True, text=True, timeout=240)
            cap.terminate()
            cap.wait(timeout=10)
            check(proc.returncode == 0, f"the {mode} run completed ({proc.returncode}): {proc.stdout[-300:]}")
            everyone_arrived(summary(out), expected=[1, 2])
            with open(wire, "rb") as f:
                captured[mode] = f.read()
        # Agent 1's start, (-4, 0, 0) m, as the three little-endian doubles of a position in a sample (its
        # announcement, and its sensing at step 0).
        marker = struct.pack("<3d", -4.0, 0.0, 0.0)
        check(marker in captured["plain"], f"the plain capture ({len(captured['plain'])} bytes) holds agent 1's start")
        check(len(captured["secure"]) > 100000 and marker not in captured["secure"],
              f"the secure capture ({len(captured['secure'])} bytes) does not hold it")


def test_lease_too_long(args, work):
    """An agent whose participant's lease is longer than the world's --liveliness (3 s against 1 s, as another DDS
    implementation's default would be) is rejected at admission, exits 3, and the event says why; the other
    agent arrives."""
    out = os.path.join(work, "run")
    name = scenario(args, "case1-swap")
    with Processes(args.bin, args.domain, work) as ps:
        world = ps.world(name, out, "--liveliness", "1", "--start-timeout", "10")
        slow = ps.agent("agent-1", "--scenario", name, "--id", "1", "--liveliness", "3")
        ps.agent("agent-2", "--scenario", name, "--id", "2")
        check(exited(slow, 60) and slow.returncode == 3, f"agent 1 was refused and exited 3 ({slow.returncode})")
        check(exited(world, 120) and world.returncode == 0, f"the world finished ({world.returncode})")
    why = [e["detail"] for e in events(out) if e["event"] == "reject" and e["id"] == "1"]
    check(any("lease is 3 s" in d and "--liveliness 1 s" in d for d in why), f"the event says why: {why}")
    everyone_arrived(summary(out), but=(1,))


def test_realtime(args, work):
    out = os.path.join(work, "run")
    proc = launch(args.root, args.bin, args.domain, scenario(args, "case1-swap"), out,
                  "--world-arg=--mode=realtime", "--world-arg=--time-scale=3")
    check(proc.returncode == 0, f"the launcher exited {proc.returncode}")
    everyone_arrived(summary(out))


def running_launcher(args, name, out, *extra):
    """scripts/launch on scenario `name` in the background, once its run has reached t = 1 s."""
    cmd = [sys.executable, os.path.join(args.root, "scripts", "launch"), scenario(args, name), "--out", out,
           "--domain", str(args.domain), "--bin", args.bin, *extra]
    launcher = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wait_for(lambda: sim_time(out) >= 1.0, 60, "the run to start")
    return launcher


def swirl_processes(domain):
    """swirl processes on this test's domain still alive, from /proc."""
    return procs.processes(domain, procs.SWIRL_PROGRAMS)


def test_interrupt(args, work):
    out = os.path.join(work, "run")
    launcher = running_launcher(args, "circle-16", out, "--world-arg=--mode=realtime")
    try:
        check(len(swirl_processes(args.domain)) == 17, f"17 processes run ({len(swirl_processes(args.domain))})")
        launcher.send_signal(signal.SIGINT)
        check(exited(launcher, 30), "the launcher stops on Ctrl-C")
        print(launcher.stdout.read()[-2000:])
    finally:
        if launcher.poll() is None:
            launcher.kill()
    check(swirl_processes(args.domain) == [], "no swirl process is left behind")
    s = summary(out)
    check(s["time"] > 1.0 and len(s["agents"]) == 16, f"the world wrote its summary at t = {s['time']:.2f} s")
    check(s["complete"] is True, "the summary says the run completed (the world finished its step and wrote it)")
    check(all(v == "left" for v in statuses(s).values()), f"every agent left: {statuses(s)}")
    check(sum(e["event"] == "leave" for e in events(out)) == 16, "events.csv records sixteen leaves")


TESTS = {
    "launcher-interrupt": test_interrupt,
    "run-ends-first": test_run_ends_first,
    "nobody-comes": test_nobody_comes,
    "announced-differs": test_announced_differs,
    "secure-impersonation": test_secure_impersonation,
    "secure-rejoin": test_secure_rejoin,
    "absent-noted": test_absent_noted,
    "secure-on-the-wire": test_secure_on_the_wire,
    "lease-too-long": test_lease_too_long,
    "case1-three-processes": test_case1,
    "lockstep-reproduces-sim": test_reproduces,
    "case5-nine-processes": test_case5,
    "case5-kills": test_case5_kills,
    "case7-processes": test_case7,
    "kill-detected": test_kill,
    "silent-agent": test_silent_agent,
    "lapse-before-start": test_lapse_before_start,
    "add-mid-run": test_add,
    "agent-leaves": test_leave,
    "agent-host": test_agent_host,
    "multi-host": test_multi_host,
    "world-killed": test_world_killed,
    "world-resumed": test_world_resumed,
    "agent-before-world": test_agent_first,
    "crash-before-admission": test_crash_before_admission,
    "overlapping-start-rejected": lambda a, w: test_rejections(a, w, False),
    "duplicate-id-refused": lambda a, w: test_rejections(a, w, True),
    "rogue-commands": test_rogue,
    "agent-frozen": test_freeze,
    "secure-case5": test_secure,
    "agents-killed": test_kills,
    "lossy-10": lambda a, w: test_lossy(a, w, 10),
    "lossy-30": lambda a, w: test_lossy(a, w, 30),
    "realtime": test_realtime,
    "robots-reproduce-sim": test_robots_reproduce,
    "robot-over-limit": test_robot_over_limit,
    "refused-while-waiting": test_refused_while_waiting,
}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("test", choices=sorted(TESTS))
    p.add_argument("--bin", required=True)
    p.add_argument("--root", required=True)
    p.add_argument("--domain", type=int, required=True)
    p.add_argument("--work", required=True)
    args = p.parse_args()
    work = os.path.join(args.work, args.test)
    subprocess.run(["rm", "-rf", work])
    os.makedirs(work)
    TESTS[args.test](args, work)
    finish(args.test)


if __name__ == "__main__":
    main()
