# Two lanes apart: agent 1 is a swirl_agent, agent 2 the Cyclone DDS agent of tests/cyclone (a plain attractor,
# with no conflict resolution), so their paths need not cross.
name: cyclone-two-lanes
dimension: 2
workspace: {min: [-10, -10], max: [10, 10]}
run: {dt: 0.01, duration: 60}
agent_defaults: {radius: 0.5, delta: 1.0}
agents:
  - {id: 1, start: [-6, 4], goal: [6, 4]}
  - {id: 2, start: [-6, -4], goal: [6, -4]}
