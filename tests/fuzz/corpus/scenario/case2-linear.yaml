# Case 2 (figure 15): Case 1 with the linear weight profile of eq. 45; the measure is max_curvature.
name: case2-linear
dimension: 2
workspace: {min: [-10, -10], max: [10, 10]}
run: {dt: 0.001, duration: 40, integrator: rk4, arrival_tolerance: 0.05, curvature_min_speed: 0.032}
agent_defaults:
  radius: 1
  delta: 1.5
  profile: linear
  crf: {form: linear, kr: 2, kt: 1}
  prf: {kind: attractor, kg: 0.4, max_speed: none}
agents:
  - {id: 1, start: [-4, 0], goal: [4, 0]}
  - {id: 2, start: [4, 0], goal: [-4, 0]}
