# Case 7 (figure 24): two robots exchange positions in a cluttered environment that neither knows; each builds
# its own harmonic purpose field from what its own ring senses, and they meet only through their CRFs.
name: case7-swap-unknown-clutter
dimension: 2
workspace: {min: [-10, -6], max: [10, 6]}
run: {dt: 0.01, duration: 120, integrator: euler, arrival_tolerance: 0.05, deadlock_window: 15}
agent_defaults:
  radius: 0.5
  delta: 1.0
  sensing_range: 1.5
  crf: {kr: 2, kt: 1}
  guard: {gain: 10, epsilon: 0.3}
  prf: {kind: harmonic, map: unknown, cell: 0.25, kg: 0.5, max_speed: 1}
obstacles:
  - {type: box, min: [-5, -1.2], max: [-4, 3]}
  - {type: circle, center: [-1, -2.5], radius: 1.3}
  - {type: box, min: [1, -0.5], max: [2.2, 4]}
  - {type: circle, center: [4.5, 1.2], radius: 1.0}
  - {type: box, min: [4, -4], max: [6, -2.5]}
  - {type: polygon, vertices: [[-2.5, 2], [-0.5, 2.5], [-1.5, 4.5]]}
agents:
  - {id: 1, start: [-8, 0.5], goal: [8, 0]}
  - {id: 2, start: [8, 0], goal: [-8, 0.5]}
