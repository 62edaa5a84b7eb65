# Case 1 (figures 13, 14): two discs swap places in free space, eq. 43 and 44.
name: case1-swap
dimension: 2
workspace: {min: [-10, -10], max: [10, 10]}
run: {dt: 0.001, duration: 40, integrator: rk4, arrival_tolerance: 0.05}
agent_defaults:
  radius: 1
  delta: 1.5
  profile: linear
  crf: {form: linear, kr: 2, kt: 1}
  prf: {kind: attractor, kg: 0.4, max_speed: none}   # the paper's unsaturated Kg (xr - x)
agents:
  - {id: 1, start: [-4, 0], goal: [4, 0]}
  - {id: 2, start: [4, 0], goal: [-4, 0]}
