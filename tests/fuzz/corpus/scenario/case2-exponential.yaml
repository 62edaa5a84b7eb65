# Case 2 (figure 15): Case 1 with the exponential weight profile of eq. 45; the measure is max_curvature.
name: case2-exponential
dimension: 2
workspace: {min: [-10, -10], max: [10, 10]}
run: {dt: 0.001, duration: 40, integrator: rk4, arrival_tolerance: 0.05, curvature_min_speed: 0.032}
agent_defaults:
  radius: 1
  delta: 1.5
  profile: exponential
  beta: 0.05
  sensing_range: 3          # sigma(3) = beta^2 = 0.0025: the ring reaches where the weight still acts
  # T_i = radius + sensing_range = 4: the widest ring that keeps the zones of goals 8 apart disjoint (eq. 3)
  crf: {form: linear, kr: 2, kt: 1}
  prf: {kind: attractor, kg: 0.4, max_speed: none}
agents:
  - {id: 1, start: [-4, 0], goal: [4, 0]}
  - {id: 2, start: [4, 0], goal: [-4, 0]}
