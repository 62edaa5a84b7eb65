# Lanes: two groups pass each other on a road 6.240000 m wide between walls (Case 5 of the paper, generalised).

name: lanes-3-seed1
dimension: 2
workspace: {min: [-10.66, -3.12], max: [10.66, 3.12]}
run: {dt: 0.01, duration: 52.24}
agent_defaults:
  radius: 0.5
  delta: 0.8
obstacles:
  - {type: wall, point: [0, 3.12], normal: [0, -1]}
  - {type: wall, point: [0, -3.12], normal: [0, 1]}
agents:
  - {id: 1, start: [-2.6, 1.56], goal: [8.06, 0], prf: {kind: constant, velocity: [1, 0]}}
  - {id: 2, start: [-2.6, -1.56], goal: [8.06, 0], prf: {kind: constant, velocity: [1, 0]}}
  - {id: 3, start: [2.6, 1.56], goal: [-8.06, 0], prf: {kind: constant, velocity: [-1, 0]}}
