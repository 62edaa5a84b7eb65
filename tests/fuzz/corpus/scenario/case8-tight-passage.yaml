# Case 8 (figures 25-27): the only way through the wall is a corridor with room for one robot at a time, which
# breaks condition 3 of eq. 23. The two robots meet inside it; the deadlock must be detected and reported.
name: case8-tight-passage
dimension: 2
workspace: {min: [-10, -6], max: [10, 6]}
run: {dt: 0.01, duration: 200, integrator: euler, arrival_tolerance: 0.05, deadlock_window: 10}
agent_defaults:
  radius: 0.5
  delta: 1.0
  sensing_range: 1.5
  crf: {kr: 2, kt: 1}
  guard: {gain: 10, epsilon: 0.2}
  prf: {kind: harmonic, map: known, cell: 0.2, kg: 0.5, max_speed: 1}
obstacles:
  - {type: box, min: [-2, 0.75], max: [2, 6]}     # the wall above the corridor
  - {type: box, min: [-2, -6], max: [2, -0.75]}   # and below: a corridor 1.5 wide and 4 long
agents:
  - {id: 1, start: [-7, 0], goal: [7, 0]}
  - {id: 2, start: [7, 0], goal: [-7, 0]}
