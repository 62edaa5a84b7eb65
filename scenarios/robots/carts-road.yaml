# Case 5 with carts: the paper's road with side rails, and two groups of four capsule-shaped carts passing each
# other. Each cart is a capsule 2.8 m long and 1.2 m wide (caps of radius 0.6 on a 1.6 m segment), lying along
# the road; it translates and never turns. Sensing, the CRF and the safety filter act on the true shapes.
name: carts-road
dimension: 2
workspace: {min: [-14, -3], max: [14, 3]}
run: {dt: 0.01, duration: 60, integrator: euler, arrival_tolerance: 0.05}
agent_defaults:
  shape: {type: capsule, radius: 0.6, length: 1.6}
  delta: 0.3
  profile: linear
  crf: {form: linear, kr: 20, kt: 10}
  guard: {gain: 30, epsilon: 0}
obstacles:
  - {type: wall, point: [0, 3], normal: [0, -1]}
  - {type: wall, point: [0, -3], normal: [0, 1]}
agents:
  - {id: 1, start: [2, 1.3], goal: [-10, 0], prf: {kind: constant, velocity: [-1, 0]}}
  - {id: 2, start: [5.2, 1.3], goal: [-10, 0], prf: {kind: constant, velocity: [-1, 0]}}
  - {id: 3, start: [2, -1.3], goal: [-10, 0], prf: {kind: constant, velocity: [-1, 0]}}
  - {id: 4, start: [5.2, -1.3], goal: [-10, 0], prf: {kind: constant, velocity: [-1, 0]}}
  - {id: 5, start: [-2, 1.3], goal: [10, 0], prf: {kind: constant, velocity: [1, 0]}}
  - {id: 6, start: [-5.2, 1.3], goal: [10, 0], prf: {kind: constant, velocity: [1, 0]}}
  - {id: 7, start: [-2, -1.3], goal: [10, 0], prf: {kind: constant, velocity: [1, 0]}}
  - {id: 8, start: [-5.2, -1.3], goal: [10, 0], prf: {kind: constant, velocity: [1, 0]}}
