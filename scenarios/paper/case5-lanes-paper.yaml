# Case 5 (figure 20) as the paper has it: swirl's safety filter off, so the paper's soft rail guard shows (the discs
# press up to 0.18 m into the rails). case5-lanes.yaml is the same road with swirl's defaults.
# Two groups of four pass each other on a road with side rails (eq. 46).
# The PRF is constant; an agent arrives when it crosses the finish line through its goal, normal to its flow.
# The rails are walls at |y| = 3, so the centres live in |y| <= 2; the guard is the paper's 30 * penetration.
name: case5-lanes-paper
dimension: 2
workspace: {min: [-12, -3], max: [12, 3]}
run: {dt: 0.002, duration: 40, integrator: euler, arrival_tolerance: 0.05}
agent_defaults:
  safety: false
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
  - {id: 8, start: [-5, -1.3], goal: [9, 0], prf: {kind: constant, velocity: [1, 0]}}
