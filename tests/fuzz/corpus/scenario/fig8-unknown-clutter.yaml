# Figure 8: one agent in an unknown cluttered environment. Its purpose field is the harmonic potential of eq. 13,
# built only from the boundary its ring has seen, and solved again at each discovery. A U-shaped trap lies on the
# straight line to the goal: an attractor would stop inside it.
name: fig8-unknown-clutter
dimension: 2
workspace: {min: [-10, -10], max: [10, 10]}
run: {dt: 0.01, duration: 120, integrator: euler, arrival_tolerance: 0.05, deadlock_window: 15}
agent_defaults:
  radius: 0.5
  delta: 1.0
  sensing_range: 1.5
  guard: {gain: 10, epsilon: 0.3}
  prf: {kind: harmonic, map: unknown, cell: 0.25, kg: 0.5, max_speed: 1}
obstacles:
  - {type: box, min: [-1, 1.5], max: [2.5, 2.2]}      # a U open towards the start: its top ...
  - {type: box, min: [1.8, -2], max: [2.5, 2.2]}      # ... its closed end ...
  - {type: box, min: [-1, -2], max: [2.5, -1.3]}      # ... and its bottom
  - {type: circle, center: [-5, 4], radius: 1.2}
  - {type: circle, center: [5, -5], radius: 1.5}
  - {type: box, min: [4, 3], max: [8, 4]}
  - {type: polygon, vertices: [[-6, -6], [-3, -7], [-4, -4]]}
agents:
  - {id: 1, start: [-8, 0], goal: [8, 0.5]}
