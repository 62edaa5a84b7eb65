# Eight double integrators in 3-D: from the corners of a cube to the opposite corners. Velocity is state and the
# command is the acceleration, at most 1 m/s^2; the safety filter keeps every body able to stop within its share of
# each gap (docs/design.md, "Robots").
name: double-integrators-3d
dimension: 3
workspace: {min: [-8, -8, -8], max: [8, 8, 8]}
circulation_axis: [0, 1, 2]  # along no line between two starts: a pair head-on along the axis would not circulate
run: {dt: 0.05, duration: 120}
agent_defaults:
  radius: 0.5
  delta: 1.0
  max_speed: 1.0
  prf: {kind: attractor, kg: 0.5, max_speed: 1.0}
  dynamics: {model: double_integrator, max_acceleration: 1.0}
agents:
  - {id: 1, start: [-4, -4, -4], goal: [4, 4, 4]}
  - {id: 2, start: [4, -4, -4], goal: [-4, 4, 4]}
  - {id: 3, start: [-4, 4, -4], goal: [4, -4, 4]}
  - {id: 4, start: [4, 4, -4], goal: [-4, -4, 4]}
  - {id: 5, start: [-4, -4, 4], goal: [4, 4, -4]}
  - {id: 6, start: [4, -4, 4], goal: [-4, 4, -4]}
  - {id: 7, start: [-4, 4, 4], goal: [4, -4, -4]}
  - {id: 8, start: [4, 4, 4], goal: [-4, -4, -4]}
