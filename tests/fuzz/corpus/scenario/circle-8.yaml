# The circle benchmark: 8 agents on a circle of radius 8.000 go to the antipodal points.
# Default controller (capped attractor |ug| <= 1, contact barrier); Kr = 2, Kt = 1, delta = 1.5.
name: circle-8
dimension: 2
workspace: {min: [-11.000, -11.000], max: [11.000, 11.000]}
run: {dt: 0.01, duration: 92, integrator: euler, arrival_tolerance: 0.05}
agent_defaults: {radius: 1, delta: 1.5, crf: {kr: 2, kt: 1}, prf: {kind: attractor, kg: 0.4, max_speed: 1}}
agents:
  - {id: 0, start: [8.000000, 0.000000], goal: [-8.000000, -0.000000]}
  - {id: 1, start: [5.656854, 5.656854], goal: [-5.656854, -5.656854]}
  - {id: 2, start: [0.000000, 8.000000], goal: [-0.000000, -8.000000]}
  - {id: 3, start: [-5.656854, 5.656854], goal: [5.656854, -5.656854]}
  - {id: 4, start: [-8.000000, 0.000000], goal: [8.000000, -0.000000]}
  - {id: 5, start: [-5.656854, -5.656854], goal: [5.656854, 5.656854]}
  - {id: 6, start: [-0.000000, -8.000000], goal: [0.000000, 8.000000]}
  - {id: 7, start: [5.656854, -5.656854], goal: [-5.656854, 5.656854]}
