# Case 5's road with agent 8 replaced by a body that holds still from the start: a non-cooperative agent sitting on
# its goal at (0, -1.41), where the two groups meet. The seven others knot around it by t = 10 s: agents 1 and 3
# (bound west) and 5, 6 and 7 (bound east) hold each other in front of it, each one's nominal command pointing into
# its contacts, so that the safety filter leaves 0. Giving way (docs/design.md, "Getting past still bodies") undoes
# the knot: every agent arrives by t = 75.5 s; without it the knot holds until t = 160 s.
# Run: build/world/swirl_sim scenarios/findings/case5-still-agent.yaml --out runs/still-agent
name: case5-still-agent
dimension: 2
workspace: {min: [-12, -3], max: [12, 3]}
run: {dt: 0.002, duration: 120, integrator: euler, arrival_tolerance: 0.05}
agent_defaults:
  radius: 1
  delta: 0.2
  profile: linear
  crf: {form: linear, kr: 20, kt: 10}
  guard: {gain: 30, epsilon: 0}
obstacles:
  - {type: wall, point: [0, 3], normal: [0, -1]}
  - {type: wall, point: [0, -3], normal: [0, 1]}
agents:
  - {id: 1, start: [2, 1.3], goal: [-9, 0], prf: {kind: constant, velocity: [-1, 0]}}
  - {id: 2, start: [5, 1.3], goal: [-9, 0], prf: {kind: constant, velocity: [-1, 0]}}
  - {id: 3, start: [2, -1.3], goal: [-9, 0], prf: {kind: constant, velocity: [-1, 0]}}
  - {id: 4, start: [5, -1.3], goal: [-9, 0], prf: {kind: constant, velocity: [-1, 0]}}
  - {id: 5, start: [-2, 1.3], goal: [9, 0], prf: {kind: constant, velocity: [1, 0]}}
  - {id: 6, start: [-5, 1.3], goal: [9, 0], prf: {kind: constant, velocity: [1, 0]}}
  - {id: 7, start: [-2, -1.3], goal: [9, 0], prf: {kind: constant, velocity: [1, 0]}}
  - {id: 8, start: [0, -1.41], goal: [0, -1.41], cooperative: false}
