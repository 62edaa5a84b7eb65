# Case 4 (figure 18): three discs on an equilateral triangle (circumradius 4; the paper gives
# none) go to the opposite points through the centre.
name: case4-triangle-all-cooperative
dimension: 2
workspace: {min: [-10, -10], max: [10, 10]}
run: {dt: 0.001, duration: 60, integrator: rk4, arrival_tolerance: 0.05}
agent_defaults:
  radius: 1
  delta: 1.5
  profile: linear
  crf: {form: linear, kr: 2, kt: 1}
  prf: {kind: attractor, kg: 0.4, max_speed: none}
agents:
  - {id: 1, start: [0, 4], goal: [0, -4]}
  - {id: 2, start: [-3.4641016151377544, -2], goal: [3.4641016151377544, 2], cooperative: true}
  - {id: 3, start: [3.4641016151377544, -2], goal: [-3.4641016151377544, 2]}
