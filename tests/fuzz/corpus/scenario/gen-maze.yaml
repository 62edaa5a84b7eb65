# A maze of 4 x 4 cells 6.240000 m wide; the groups in opposite corner cells trade places.

name: maze-3-seed1
dimension: 2
workspace: {min: [0, 0], max: [26.46, 26.46]}
run: {dt: 0.01, duration: 329.6, deadlock_window: 60}
agent_defaults:
  radius: 0.5
  delta: 0.8
  prf: {kind: harmonic, cell: 0.25}
obstacles:
  - {type: box, min: [-0.5, 6.24], max: [6.74, 6.74]}
  - {type: box, min: [6.24, 6.24], max: [6.74, 13.48]}
  - {type: box, min: [6.24, 12.98], max: [6.74, 20.22]}
  - {type: box, min: [12.98, -0.5], max: [13.48, 6.74]}
  - {type: box, min: [12.98, 6.24], max: [13.48, 13.48]}
  - {type: box, min: [12.98, 12.98], max: [13.48, 20.22]}
  - {type: box, min: [19.72, 12.98], max: [20.22, 20.22]}
  - {type: box, min: [12.98, 19.72], max: [20.22, 20.22]}
  - {type: box, min: [19.72, 6.24], max: [26.96, 6.74]}
agents:
  - {id: 1, start: [4.29, 4.29], goal: [24.31, 24.51]}
  - {id: 2, start: [18.59, 4.29], goal: [12.87, 24.51]}
  - {id: 3, start: [12.87, 21.65], goal: [1.43, 4.29]}
