"""swirl_tools, the package the Python tools share: the process scanner finds a run's processes by their domain,
and the run reader leaves out the half-written line a killed world leaves."""
import os
import subprocess
import sys
import time

import pytest

sys.path.insert(0, os.path.join(os.environ.get("SWIRL_ROOT", os.path.join(os.path.dirname(__file__), "..", "..")),
                                "scripts"))
from swirl_tools import procs, runs  # noqa: E402


@pytest.mark.parametrize("argv, environ, domain", [
    (["--domain", "7"], {}, 7),
    (["--domain=8"], {}, 8),
    (["-d", "9", "--id", "3"], {}, 9),
    (["--id", "3"], {"SWIRL_DOMAIN": "11"}, 11),
    (["--id", "3"], {}, 0),
    (["--domain", "x"], {}, None),
])
def test_domain_of_reads_the_flag_then_the_environment(argv, environ, domain):
    assert procs.domain_of(argv, environ) == domain


def sleeper(name, *args, env=None):
    """A process whose argv[0] is `name`, alive until killed."""
    return subprocess.Popen([name, "-c", "import time; time.sleep(60)", *args], executable=sys.executable,
                            env=env)


def wait_for(condition, seconds=10.0):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.02)
    return False


def test_processes_are_found_by_name_and_domain_and_gone_when_killed():
    mine = [sleeper("swirl_agent", "--domain", "201"),
            sleeper("swirl_world", env=dict(os.environ, SWIRL_DOMAIN="201")),
            sleeper("fast-discovery-server", "-p", str(11811 + 201))]
    others = [sleeper("swirl_agent", "--domain", "202"), sleeper("not_swirl", "--domain", "201")]
    try:
        want = {(p.pid, n) for p, n in zip(mine, ("swirl_agent", "swirl_world", "fast-discovery-server"))}
        assert wait_for(lambda: set(procs.processes(201)) == want), procs.processes(201)
        assert {n for _, n in procs.processes(201, procs.SWIRL_PROGRAMS)} == {"swirl_agent", "swirl_world"}
        assert procs.rss_mib(mine[0].pid) > 1.0
        assert procs.cpu_seconds(mine[0].pid) >= 0.0
    finally:
        for p in mine + others:
            p.kill()
            p.wait()
    assert procs.processes(201) == []
    assert procs.rss_mib(mine[0].pid) is None


HEADER = "step,time,id,status,x,y,z\n"


def write_run(tmp_path, trajectories):
    (tmp_path / "trajectories.csv").write_text(trajectories)
    (tmp_path / "summary.json").write_text('{"agents": [], "dt": 0.1}')
    (tmp_path / "scenario.yaml").write_text("name: t\n")
    (tmp_path / "events.csv").write_text("step,time,id,event,detail\n0,0,1,admit,\"\"\n")
    return str(tmp_path)


def test_a_half_written_last_line_is_left_out(tmp_path):
    run = runs.Run(write_run(tmp_path, HEADER + "0,0,1,active,0,0,0\n0,0,2,active,1,0,0\n1,0.1,1,act"))
    assert sorted(run.rows) == [1, 2]
    assert [r["step"] for r in run.rows[1]] == ["0"]
    assert run.events[0]["event"] == "admit"


def test_a_complete_file_is_read_whole(tmp_path):
    run = runs.Run(write_run(tmp_path, HEADER + "0,0,1,active,0,0,0\n1,0.1,1,arrived,0.1,0,0\n"))
    assert [r["status"] for r in run.rows[1]] == ["active", "arrived"]


def test_not_a_run_names_the_file(tmp_path):
    with pytest.raises(runs.NotARun, match="trajectories.csv: missing"):
        runs.Run(str(tmp_path))
    path = write_run(tmp_path, "id,x\n1,2\n")
    with pytest.raises(runs.NotARun, match="not a swirl trajectories.csv"):
        runs.Run(path).rows
