"""scripts/launch SCENARIO --out DIR: a distributed swirl run on this machine.

Starts swirl_world and one swirl_agent process per agent of the scenario, schedules kills and additions at
simulation times, streams a short progress line, collects the exit statuses and prints the summary.
Ctrl-C stops everything; no process is left behind.

  --kill ID@T                 SIGKILL agent ID's process at simulation time T [s]
  --leave ID@T                SIGTERM agent ID's process at time T: it leaves the run
  --add ID:X,Y:GX,GY@T        start a new agent with this id, start and goal at time T
  --add '{id: 9, start: [1, 2], goal: [3, 4], radius: 0.8}@T'   the same, as a scenario agent entry
  --domain N                  DDS domain id (default: $SWIRL_DOMAIN or 0)
  --world-arg ARG             passed to swirl_world (repeatable), e.g. --world-arg=--mode=realtime
  --agent-arg ARG             passed to every swirl_agent (repeatable), e.g. --agent-arg=--liveliness=3
  --secure DIR                DDS Security for the world and every agent (scripts/make-security DIR IDS...)
  --hosts K                   host mode: the scenario's agents in K swirl_agent --ids processes instead of one each
                              (--kill ID@T then kills the host that runs agent ID, with all its agents)
  --discovery-server [IP:PORT]
                              discover through a Fast DDS Discovery Server: the one at IP:PORT, or, without a value,
                              one started here on 127.0.0.1 (port 11811 + domain) and stopped at the end
  --pace N                    start at most N agent processes per second (default: all at once)

An agent process that dies of a signal the launcher did not send before the world heard any of its agents (a crash
while it joins, in DDS discovery or the security handshake) is started again, up to 3 times, and the launcher
says so; its exit statuses list every try. Once the world has its announcement, a death is the run's to notice.
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import time

import swirl_tools

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def fail(message):
    swirl_tools.fail("launch", message)


def scenario_ids(path):
    """The agent ids a scenario lists, found by a line scanner over its agents block: the ids are all the launcher
    needs, and swirl_world validates the whole file when it starts."""
    ids = []
    in_agents = False
    with open(path) as f:
        for line in f:
            if re.match(r"^agents\s*:", line):
                in_agents = True
                continue
            if in_agents and re.match(r"^\S", line):
                in_agents = False
            if in_agents:
                m = re.search(r"\bid\s*:\s*(\d+)", line)
                if m:
                    ids.append(int(m.group(1)))
    return ids


def id_ranges(ids):
    """[1, 2, 3, 7] -> '1-3,7' (the --ids form)."""
    out, run = [], []
    for i in sorted(ids):
        if run and i == run[-1] + 1:
            run.append(i)
            continue
        if run:
            out.append(f"{run[0]}-{run[-1]}" if len(run) > 1 else str(run[0]))
        run = [i]
    if run:
        out.append(f"{run[0]}-{run[-1]}" if len(run) > 1 else str(run[0]))
    return ",".join(out)


def parse_time(text, flag):
    if "@" not in text:
        fail(f"{flag} '{text}': needs @T, the simulation time [s]")
    what, _, t = text.rpartition("@")
    try:
        t = float(t)
    except ValueError:
        fail(f"{flag} '{text}': '{t}' is not a time in seconds")
    if not t >= 0:
        fail(f"{flag} '{text}': the time must be >= 0")
    return what, t


def parse_add(text):
    what, t = parse_time(text, "--add")
    if what.strip().startswith("{"):
        m = re.search(r"\bid\s*:\s*(\d+)", what)
        if not m:
            fail(f"--add '{text}': the agent entry needs an id")
        return {"id": int(m.group(1)), "spec": what, "time": t}
    parts = what.split(":")
    if len(parts) != 3 or not parts[0].isdigit():
        fail(f"--add '{text}': expected ID:X,Y:GX,GY@T or a YAML agent entry")
    return {"id": int(parts[0]), "start": parts[1], "goal": parts[2], "time": t}


class SimClock:
    """Reads the simulation time the world has reached from the tail of trajectories.csv."""

    def __init__(self, out):
        self.path = os.path.join(out, "trajectories.csv")
        self.time = 0.0
        self.statuses = {}

    def poll(self):
        try:
            with open(self.path, "rb") as f:
                f.seek(0, os.SEEK_END)
                size = f.tell()
                f.seek(max(0, size - 65536))
                lines = f.read().decode(errors="replace").split("\n")[1:-1]
        except OSError:
            return self.time
        last_step, statuses = None, {}
        for line in reversed(lines):
            cells = line.split(",")
            if len(cells) < 4 or not cells[0].isdigit():
                continue
            if last_step is None:
                last_step = cells[0]
                self.time = float(cells[1])
            if cells[0] != last_step:
                break
            statuses[cells[2]] = cells[3]
        if statuses:
            self.statuses = statuses
        return self.time


def parse_args():
    p = argparse.ArgumentParser(prog="launch", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("scenario")
    p.add_argument("--out", required=True)
    p.add_argument("--kill", action="append", default=[])
    p.add_argument("--leave", action="append", default=[])
    p.add_argument("--add", action="append", default=[])
    p.add_argument("--domain", type=int, default=int(os.environ.get("SWIRL_DOMAIN", "0")))
    p.add_argument("--bin", default=os.environ.get("SWIRL_BIN", os.path.join(ROOT, "build")))
    p.add_argument("--world-arg", action="append", default=[])
    p.add_argument("--agent-arg", action="append", default=[])
    p.add_argument("--timeout", type=float, default=600.0, help="wall-clock limit for the whole run [s]")
    p.add_argument("--quiet", action="store_true")
    p.add_argument("--secure", help="DDS Security with the files of scripts/make-security in this folder")
    p.add_argument("--hosts", type=int, default=0)
    p.add_argument("--discovery-server", nargs="?", const="start", default=None)
    p.add_argument("--pace", type=float, default=0.0)
    args = p.parse_args()
    if args.hosts < 0:
        fail(f"--hosts {args.hosts}: must be >= 1")
    if args.pace < 0:
        fail(f"--pace {args.pace}: must be > 0 processes per second")
    if args.hosts and args.secure:
        fail("--hosts with --secure: a secure agent process has one identity, so it runs one agent")
    if not os.path.isfile(args.scenario):
        fail(f"{args.scenario}: no such file")
    if not 0 <= args.domain <= 232:
        fail(f"--domain {args.domain}: must be in [0, 232]")
    return args


def schedule(args, ids):
    """The kills and leaves ({id, time, signal, flag}) and the additions ({id, time, spec or start and goal})."""
    kills = []
    for flag, values, sig in (("--kill", args.kill, signal.SIGKILL), ("--leave", args.leave, signal.SIGTERM)):
        for k in values:
            what, t = parse_time(k, flag)
            if not what.isdigit():
                fail(f"{flag} '{k}': expected ID@T")
            kills.append({"id": int(what), "time": t, "signal": sig, "flag": flag})
    adds = [parse_add(a) for a in args.add]
    known = set(ids) | {a["id"] for a in adds}
    for k in kills:
        if k["id"] not in known:
            fail(f"{k['flag']} {k['id']}@{k['time']}: no agent has id {k['id']}")
    return kills, adds


class Processes:
    """The run's child processes by name (world, agent-ID, host-K, discovery-server), each in its own process group,
    with its output in logs/NAME.log."""

    AGENTS = ("agent-", "host-")  # single agents and agent hosts

    def __init__(self, logs, domain):
        self.logs = logs
        self.env = dict(os.environ, SWIRL_DOMAIN=str(domain))
        self.children = {}  # name -> Popen

    def start(self, name, cmd, again=False):
        """Starts `name`; `again`: the same process once more after it died, its log and earlier tries kept."""
        log = open(os.path.join(self.logs, name + ".log"), "a" if again else "w")
        child = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=self.env, start_new_session=True)
        child.log = log
        child.cmd = cmd
        child.tries = self.children[name].tries + [self.children[name].returncode] if again else []
        self.children[name] = child
        return child

    def signal(self, sig, only=""):
        for name, c in self.children.items():
            if name.startswith(only) and c.poll() is None:
                try:
                    os.killpg(c.pid, sig)
                except ProcessLookupError:
                    pass

    def wait(self, seconds, only=""):
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline and any(
                c.poll() is None for n, c in self.children.items() if n.startswith(only)):
            time.sleep(0.05)

    def stop(self, world):
        """The agents leave first and the world records it; then the world finishes its record; nothing is left."""
        if world.poll() is None:
            self.signal(signal.SIGTERM, only=self.AGENTS)
            self.wait(5.0, only=self.AGENTS)
            self.signal(signal.SIGTERM, only="world")
        self.wait(10.0, only="world")
        self.wait(5.0, only=self.AGENTS)
        self.signal(signal.SIGTERM, only="discovery-server")
        self.wait(5.0)
        self.signal(signal.SIGKILL)
        for c in self.children.values():
            c.wait()
            c.log.close()


def discovery_flags(args, procs):
    """The agents' and the world's --discovery-server flags, starting a Discovery Server here if asked to."""
    if args.discovery_server == "start":
        # The server binary itself: the `fastdds discovery` wrapper is Python, and its start-up took 0.57 s of CPU
        # in the middle of the agents' start-up storm.
        port = 11811 + args.domain
        procs.start("discovery-server", ["fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", str(port)])
        return ["--discovery-server", f"127.0.0.1:{port}"]
    return ["--discovery-server", args.discovery_server] if args.discovery_server else []


def wait_until_world_waits(args, world, log):
    """The agents start once the world says it is waiting for them (it has made their writers by then): a world that
    shares two cores with a hundred starting agents took 3.5 s instead of 0.3 s to get there."""
    ready_by = time.monotonic() + 10.0
    while not ({"-q", "--quiet"} & set(args.world_arg)) and world.poll() is None and time.monotonic() < ready_by:
        with open(log) as f:
            if "waiting for" in f.read():
                return
        time.sleep(0.01)


def agent_launches(args, ids):
    """[(name, flags)]: one process per agent, or --hosts processes with a contiguous share of the ids each; and
    the host of each id."""
    if not args.hosts:
        return [(f"agent-{i}", ["--id", str(i)]) for i in ids], {}
    k = min(args.hosts, len(ids))
    shares = [ids[j * len(ids) // k:(j + 1) * len(ids) // k] for j in range(k)]
    host_of = {i: f"host-{j + 1}" for j, share in enumerate(shares) for i in share}
    return [(f"host-{j + 1}", ["--ids", id_ranges(share)]) for j, share in enumerate(shares)], host_of


class Supervisor:
    """Follows the run's simulation time and applies the schedule: kills, leaves and additions. On a terminal, one
    progress line kept up to date; none in a log."""

    RESTARTS = 3  # tries again for an agent process that crashed before its admission

    def __init__(self, args, procs, agent_cmd, kills, adds, host_of):
        self.args, self.procs, self.agent_cmd = args, procs, agent_cmd
        self.kills, self.adds, self.host_of = kills, adds, host_of
        self.signalled = set()  # the processes the schedule has signalled
        self.settled = set()  # the dead processes not to start again
        self.clock = SimClock(args.out)
        self.on_terminal = not args.quiet and sys.stdout.isatty()
        self.progress_shown = False
        self.next_line = time.monotonic()

    def restart_crashed(self, t):
        """Starts again an agent process that died of a signal nobody sent before the world heard any of its
        agents announce themselves."""
        for name, c in list(self.procs.children.items()):
            if not name.startswith(Processes.AGENTS) or name in self.signalled or c.poll() is None or c.returncode >= 0:
                continue
            if len(c.tries) >= self.RESTARTS or c in self.settled:
                continue
            ids = {i for i, host in self.host_of.items() if host == name} or {int(name[len("agent-"):])}
            if announced(self.args.out) & ids:
                # The world heard it (it holds the announcement, or admitted or refused it): a new process would be
                # refused as a second agent with its id, and the world notices this one's death itself.
                self.settled.add(c)
                continue
            self.procs.start(name, c.cmd, again=True)
            self.say(t, f"{name} died of signal {-c.returncode} before the world heard it: started again "
                        f"({len(c.tries) + 1} of {self.RESTARTS})")

    def say(self, t, what):
        print(("\r\033[K" if self.on_terminal else "") + f"launch: t = {t:.2f} s: " + what, flush=True)

    def tick(self):
        t = self.clock.poll()
        for k in [k for k in self.kills if k["time"] <= t]:
            self.kills.remove(k)
            name = self.host_of.get(k["id"], f"agent-{k['id']}")
            self.signalled.add(name)  # the schedule owns its fate from now on, even if it died just before
            c = self.procs.children.get(name)
            if c and c.poll() is None:
                os.killpg(c.pid, k["signal"])
                what = "killed agent {} (SIGKILL)" if k["signal"] == signal.SIGKILL else "agent {} leaves (SIGTERM)"
                who = str(k["id"])
                if k["id"] in self.host_of:
                    who += f" with all of {self.host_of[k['id']]}"
                self.say(t, what.format(who))
        for a in [a for a in self.adds if a["time"] <= t]:
            self.adds.remove(a)
            which = ["--spec", a["spec"]] if "spec" in a else ["--id", str(a["id"]), "--start", a["start"],
                                                               "--goal", a["goal"]]
            self.procs.start(f"agent-{a['id']}", self.agent_cmd(which))
            self.signalled.discard(f"agent-{a['id']}")
            self.say(t, f"added agent {a['id']}")
        self.restart_crashed(t)
        if self.on_terminal and time.monotonic() >= self.next_line:
            self.next_line += 0.5
            counts = {}
            for s in self.clock.statuses.values():
                counts[s] = counts.get(s, 0) + 1
            print(f"\rlaunch: t = {t:7.2f} s  " + "  ".join(f"{s} {counts.get(s, 0)}" for s in
                  ("arrived", "active", "failed", "deadlocked")) + " ", end="", flush=True)
            self.progress_shown = True


def announced(out):
    """The ids whose announcement the world's events.csv says it heard (join), took (admit) or refused (reject)."""
    ids = set()
    try:
        with open(os.path.join(out, "events.csv")) as f:
            for line in f:
                cells = line.split(",", 4)
                if len(cells) > 3 and cells[3] in ("join", "admit", "reject") and cells[2].lstrip("-").isdigit():
                    ids.add(int(cells[2]))
    except OSError:
        pass
    return ids


def print_summary(out, logs, children):
    def statuses(c):  # every try of a process started again, in order
        return " then ".join(str(r) for r in [*c.tries, c.returncode])
    print("launch: exit statuses: " + ", ".join(f"{n} {statuses(c)}" for n, c in sorted(children.items())))
    summary_path = os.path.join(out, "summary.json")
    if os.path.exists(summary_path):
        with open(summary_path) as f:
            s = json.load(f)
        counts = {}
        for a in s["agents"]:
            counts[a["status"]] = counts.get(a["status"], 0) + 1
        print(f"launch: {s['scenario']}: {s['steps']} steps, t = {s['time']:.3f} s; " +
              ", ".join(f"{n} {k}" for k, n in sorted(counts.items())) +
              f"; min separation {s['min_separation']}, {s['overlaps']} overlaps")
    print(f"launch: run directory {out} (logs in {logs})")


def prepare_out(out):
    """The run directory, without an old run's files (a stale trajectories.csv would mislead the clock), and its
    logs/ folder."""
    os.makedirs(out, exist_ok=True)
    for name in ("trajectories.csv", "events.csv", "summary.json", "report.json", "replay.html"):
        try:
            os.remove(os.path.join(out, name))
        except FileNotFoundError:
            pass
    logs = os.path.join(out, "logs")
    os.makedirs(logs, exist_ok=True)
    return logs


def main():
    args = parse_args()
    world_bin = os.path.join(args.bin, "world", "swirl_world")
    agent_bin = os.path.join(args.bin, "agent", "swirl_agent")
    for b in (world_bin, agent_bin):
        if not os.access(b, os.X_OK):
            fail(f"{b} is not built: run scripts/build")
    ids = scenario_ids(args.scenario)
    kills, adds = schedule(args, ids)
    logs = prepare_out(args.out)
    procs = Processes(logs, args.domain)
    interrupted = []
    signal.signal(signal.SIGINT, lambda signum, frame: interrupted.append(signum))
    signal.signal(signal.SIGTERM, lambda signum, frame: interrupted.append(signum))

    common = ["--domain", str(args.domain), *(["--secure", args.secure] if args.secure else []),
              *discovery_flags(args, procs)]
    world = procs.start("world", [world_bin, args.scenario, "--out", args.out, *common, *args.world_arg])
    wait_until_world_waits(args, world, os.path.join(logs, "world.log"))

    def agent_cmd(which):
        return [agent_bin, "--scenario", args.scenario, *which, *common, *args.agent_arg]

    launches, host_of = agent_launches(args, ids)
    for n, (name, which) in enumerate(launches):
        if args.pace and n:
            time.sleep(1.0 / args.pace)
        procs.start(name, agent_cmd(which))
    supervisor = Supervisor(args, procs, agent_cmd, kills, adds, host_of)
    began = time.monotonic()
    code = 0
    try:
        while world.poll() is None:
            if interrupted:
                print("launch: stopping (signal)", flush=True)
                break
            if time.monotonic() - began > args.timeout:
                print(f"launch: wall-clock limit of {args.timeout} s reached, stopping", flush=True)
                code = 1
                break
            supervisor.tick()
            time.sleep(0.05)
    finally:
        procs.stop(world)
    if supervisor.progress_shown:
        print()
    print_summary(args.out, logs, procs.children)
    if world.returncode != 0:
        return world.returncode if world.returncode > 0 else 1
    return code if not interrupted else 130
