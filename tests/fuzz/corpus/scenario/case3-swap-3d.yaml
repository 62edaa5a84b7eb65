# Case 3 (figure 17): the swap of Case 1 in 3-D. Circulation is the cross product with one fixed axis.
name: case3-swap-3d
dimension: 3
workspace: {min: [-10, -10, -10], max: [10, 10, 10]}
circulation_axis: [0, 0, 1]
run: {dt: 0.001, duration: 40, integrator: rk4, arrival_tolerance: 0.05}
agent_defaults:
  radius: 1
  delta: 1.5
  profile: linear
  crf: {form: linear, kr: 2, kt: 1}
  prf: {kind: attractor, kg: 0.4, max_speed: none}
agents:
  - {id: 1, start: [-4, 0.5, -2], goal: [4, -0.5, 2]}
  - {id: 2, start: [4, -0.5, 2], goal: [-4, 0.5, -2]}
