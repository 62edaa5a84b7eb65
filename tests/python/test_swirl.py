"""The Python module `swirl`, as a notebook user would use it. Run by ctest (python.pytest) with PYTHONPATH set to
the build's python/ folder, SWIRL_ROOT to the source tree and SWIRL_SIM to the swirl_sim binary."""
import csv
import math
import os
import subprocess

import numpy as np
import pytest

import swirl

ROOT = os.environ.get("SWIRL_ROOT", os.path.join(os.path.dirname(__file__), "..", ".."))
CASE1 = os.path.join(ROOT, "scenarios", "paper", "case1-swap.yaml")


def test_case1_swap_arrives_from_python():
    s = swirl.load_scenario(CASE1)
    assert [a.id for a in s.agents] == [1, 2]
    run = swirl.simulate(s)
    assert run.arrived, run.statuses
    assert run.overlaps == 0
    assert run.min_separation > 0.9  # docs/paper-results.md: 0.971 m
    # The arrays: one row per recorded step, the last one at the goals.
    assert run.positions.shape == (len(run.time), 2, 3)
    for k, a in enumerate(s.agents):
        assert np.linalg.norm(run.positions[-1, k] - a.goal) <= 0.05
    assert np.all(np.diff(run.time) > 0)
    assert ("arrive" in [e[2] for e in run.events])


def test_the_module_runs_the_same_code_as_swirl_sim(tmp_path):
    sim = os.environ.get("SWIRL_SIM")
    if not sim:
        pytest.skip("SWIRL_SIM is not set")
    subprocess.run([sim, CASE1, "--out", str(tmp_path / "sim"), "-q"], check=True, timeout=120)
    run = swirl.simulate(swirl.load_scenario(CASE1), out=str(tmp_path / "py"))
    with open(tmp_path / "sim" / "trajectories.csv") as f:
        rows = list(csv.DictReader(f))
    ids = list(run.ids)
    assert len(rows) == len(run.time) * len(ids)
    worst = max(abs(float(r[c]) - run.positions[int(r["step"]), ids.index(int(r["id"])), k])
                for r in rows for k, c in enumerate("xyz"))
    assert worst == 0.0
    assert (tmp_path / "py" / "summary.json").exists()


def test_bad_scenarios_raise_with_file_line_field_and_value(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(CASE1).read().replace("radius: 1", "radius: -1"))
    with pytest.raises(swirl.ScenarioError) as info:
        swirl.load_scenario(str(bad))
    e = info.value
    assert e.file == str(bad)
    assert e.line == 7
    assert e.field == "agent_defaults.radius"
    assert e.value == "'-1'"  # as written in the file, quoted
    with pytest.raises(ValueError):  # ScenarioError is a ValueError
        swirl.parse_scenario("agents: [", "text.yaml")


def test_generated_scenes_are_reproducible_and_solved():
    text = swirl.generate("swaps", agents=6, seed=4)
    assert text == swirl.generate("swaps", agents=6, seed=4)
    assert text != swirl.generate("swaps", agents=6, seed=5)
    s = swirl.parse_scenario(text, "swaps.yaml")
    assert s.warnings == []
    run = swirl.simulate(s)
    assert run.arrived and run.overlaps == 0
    assert set(swirl.generator_kinds()) == {"circle", "swaps", "crossing", "corridor", "lanes", "maze", "rooms"}
    with pytest.raises(ValueError, match="agents"):
        swirl.generate("circle", agents=0)


def test_narrow_passages_are_warned_about():
    s = swirl.parse_scenario(swirl.generate("corridor", agents=2, passage_scale=0.6), "corridor.yaml")
    assert any("eq. 23" in w and "convergence guarantee does not hold" in w for w in s.warnings), s.warnings
    assert swirl.needed_passage_width(s) == pytest.approx(2 * (1.3 + 1.3))


def test_the_controller_for_one_state():
    agent = swirl.load_scenario(CASE1).agents[0]  # goal (4, 0), kg 0.4, kr 2, kt 1, delta 1.5
    alone = swirl.compute_command(agent, [-4, 0])
    assert np.allclose(alone.u, alone.ug) and np.allclose(alone.ucr, 0) and np.allclose(alone.uct, 0)
    assert np.allclose(alone.ug, [0.4 * 8, 0, 0])  # Kg (C - x), unsaturated in Case 1
    # A neighbour straight ahead, inside the interaction shell: pushed back, and turned the common way.
    c = swirl.compute_command(agent, [-1, 0], neighbours=[([2.5, 0], 1.0)])
    assert c.ucr[0] < 0 and abs(c.ucr[1]) < 1e-12
    assert abs(c.uct[0]) < 1e-12 and c.uct[1] != 0
    assert np.allclose(c.u, c.ug + c.ucr + c.uct + c.uo)
    # The same neighbour on the other side circulates the other way round it: one sense of circulation for all.
    d = swirl.compute_command(agent, [-1, 0], neighbours=[([-2.5, 0], 1.0)])
    assert math.copysign(1, d.uct[1]) == -math.copysign(1, c.uct[1])
    with pytest.raises(ValueError, match="unit"):
        swirl.compute_command(agent, [0, 0], boundary=[([1, 0], [2, 0])])


def test_the_example_in_docs_python_md_runs(tmp_path, monkeypatch):
    text = open(os.path.join(ROOT, "docs", "python.md")).read()
    code = text.split("```python\n", 1)[1].split("```", 1)[0]
    monkeypatch.chdir(ROOT)
    code = code.replace('fig.savefig("case1.png")', f'fig.savefig(r"{tmp_path / "case1.png"}")')
    exec(compile(code, "docs/python.md", "exec"), {})
    assert (tmp_path / "case1.png").stat().st_size > 10000
