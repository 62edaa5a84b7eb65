# The circle benchmark: 16 agents on a circle of radius 14.006 go to the antipodal points.
# Default controller (capped attractor |ug| <= 1, contact barrier); Kr = 2, Kt = 1, delta = 1.5.
name: circle-16
dimension: 2
workspace: {min: [-17.006, -17.006], max: [17.006, 17.006]}
run: {dt: 0.01, duration: 116, integrator: euler, arrival_tolerance: 0.05}
agent_defaults: {radius: 1, delta: 1.5, crf: {kr: 2, kt: 1}, prf: {kind: attractor, kg: 0.4, max_speed: 1}}
agents:
  - {id: 0, start: [14.005635, 0.000000], goal: [-14.005635, -0.000000]}
  - {id: 1, start: [12.939520, 5.359724], goal: [-12.939520, -5.359724]}
  - {id: 2, start: [9.903479, 9.903479], goal: [-9.903479, -9.903479]}
  - {id: 3, start: [5.359724, 12.939520], goal: [-5.359724, -12.939520]}
  - {id: 4, start: [0.000000, 14.005635], goal: [-0.000000, -14.005635]}
  - {id: 5, start: [-5.359724, 12.939520], goal: [5.359724, -12.939520]}
  - {id: 6, start: [-9.903479, 9.903479], goal: [9.903479, -9.903479]}
  - {id: 7, start: [-12.939520, 5.359724], goal: [12.939520, -5.359724]}
  - {id: 8, start: [-14.005635, 0.000000], goal: [14.005635, -0.000000]}
  - {id: 9, start: [-12.939520, -5.359724], goal: [12.939520, 5.359724]}
  - {id: 10, start: [-9.903479, -9.903479], goal: [9.903479, 9.903479]}
  - {id: 11, start: [-5.359724, -12.939520], goal: [5.359724, 12.939520]}
  - {id: 12, start: [-0.000000, -14.005635], goal: [0.000000, 14.005635]}
  - {id: 13, start: [5.359724, -12.939520], goal: [-5.359724, 12.939520]}
  - {id: 14, start: [9.903479, -9.903479], goal: [-9.903479, 9.903479]}
  - {id: 15, start: [12.939520, -5.359724], goal: [-12.939520, 5.359724]}
