"""The processes of a swirl run on one machine, from /proc: swirl_world, swirl_agent and a Fast DDS Discovery Server,
each matched to its DDS domain."""
import os

SWIRL_PROGRAMS = ("swirl_world", "swirl_agent")
DISCOVERY_SERVER = "fast-discovery-server"
DISCOVERY_BASE_PORT = 11811  # a launcher's Discovery Server listens on 11811 + domain


def _read(pid, name):
    try:
        with open(f"/proc/{pid}/{name}", "rb") as f:
            return f.read()
    except OSError:
        return None


def domain_of(argv, environ):
    """The DDS domain a swirl program was given: --domain D, --domain=D, -d D, or SWIRL_DOMAIN in its environment;
    0 when none is (the programs' default). None when the value is not a number."""
    value = None
    for i, arg in enumerate(argv):
        if arg in ("--domain", "-d") and i + 1 < len(argv):
            value = argv[i + 1]
        elif arg.startswith("--domain="):
            value = arg.split("=", 1)[1]
    if value is None:
        value = environ.get("SWIRL_DOMAIN", "0")
    return int(value) if value.isdigit() else None


def _environ(pid):
    data = _read(pid, "environ") or b""
    pairs = (item.split(b"=", 1) for item in data.split(b"\0") if b"=" in item)
    return {k.decode(errors="replace"): v.decode(errors="replace") for k, v in pairs}


def processes(domain, names=SWIRL_PROGRAMS + (DISCOVERY_SERVER,)):
    """[(pid, name)] of the live processes called one of `names` that belong to `domain`. A Discovery Server belongs
    to the domain whose port (11811 + domain) is in its arguments."""
    found = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        raw = _read(pid, "cmdline")
        if not raw:
            continue
        argv = [a.decode(errors="replace") for a in raw.split(b"\0")[:-1]]
        if not argv:
            continue
        name = os.path.basename(argv[0])
        if name not in names:
            continue
        if name == DISCOVERY_SERVER:
            mine = any(str(DISCOVERY_BASE_PORT + domain) in a for a in argv[1:])
        else:
            mine = domain_of(argv[1:], _environ(pid)) == domain
        if mine:
            found.append((int(pid), name))
    return found


def rss_mib(pid):
    """The resident memory of a process [MiB], or None once it is gone."""
    data = _read(pid, "status")
    if data is None:
        return None
    for line in data.decode(errors="replace").splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    return None


def cpu_seconds(pid):
    """User plus system CPU time a process has used [s], or None once it is gone."""
    data = _read(pid, "stat")
    if data is None:
        return None
    fields = data.decode(errors="replace").rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")  # utime and stime, fields 14 and 15
