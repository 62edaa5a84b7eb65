# 3-D: three robots exchange places around box obstacles, each with its own harmonic purpose field built from
# the known map; circulation about +z. case3d-swap-boxes-unknown.yaml is the same scene in unknown space.
name: case3d-swap-boxes
dimension: 3
workspace: {min: [-6, -6, -6], max: [6, 6, 6]}
circulation_axis: [0, 0, 1]
run: {dt: 0.01, duration: 120, integrator: euler, arrival_tolerance: 0.05, deadlock_window: 15}
agent_defaults:
  radius: 0.5
  delta: 1.0
  sensing_range: 1.5
  crf: {kr: 2, kt: 1}
  guard: {gain: 10, epsilon: 0.3}
  prf: {kind: harmonic, map: known, cell: 0.5, kg: 0.5, max_speed: 1}
obstacles:
  - {type: box, min: [-1, -1, -1], max: [1, 1, 1]}
  - {type: box, min: [-4, 1.5, -3], max: [-2.5, 3, 3]}
  - {type: box, min: [2.5, -3, -3], max: [4, -1.5, 3]}
  - {type: sphere, center: [0, -3.5, 2.5], radius: 1.0}
agents:
  - {id: 1, start: [-4.5, -4.5, -1], goal: [4.5, 4.5, 1]}
  - {id: 2, start: [4.5, 4.5, 1], goal: [-4.5, -4.5, -1]}
  - {id: 3, start: [-4.5, 4.5, 4.5], goal: [4.5, -4.5, -4.5]}
