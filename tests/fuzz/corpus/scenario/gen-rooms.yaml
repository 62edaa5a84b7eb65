# Rooms with doors: 4 x 4 rooms, doors 6.240000 m wide; the groups in opposite corner rooms trade places.

name: rooms-3-seed1
dimension: 2
workspace: {min: [0, 0], max: [49.34, 49.34]}
run: {dt: 0.01, duration: 558.4, deadlock_window: 60}
agent_defaults:
  radius: 0.5
  delta: 0.8
  prf: {kind: harmonic, cell: 0.25}
obstacles:
  - {type: box, min: [11.96, -1], max: [12.46, 2.86]}
  - {type: box, min: [11.96, 9.1], max: [12.46, 11.96]}
  - {type: box, min: [-1, 11.96], max: [2.86, 12.46]}
  - {type: box, min: [9.1, 11.96], max: [11.96, 12.46]}
  - {type: box, min: [11.96, 11.96], max: [12.46, 15.32]}
  - {type: box, min: [11.96, 21.56], max: [12.46, 24.42]}
  - {type: box, min: [11.96, 11.96], max: [15.32, 12.46]}
  - {type: box, min: [21.56, 11.96], max: [24.42, 12.46]}
  - {type: box, min: [11.96, 24.42], max: [12.46, 27.78]}
  - {type: box, min: [11.96, 34.02], max: [12.46, 36.88]}
  - {type: box, min: [24.42, 11.96], max: [27.78, 12.46]}
  - {type: box, min: [34.02, 11.96], max: [36.88, 12.46]}
  - {type: box, min: [11.96, 36.88], max: [12.46, 40.24]}
  - {type: box, min: [11.96, 46.48], max: [12.46, 50.34]}
  - {type: box, min: [36.88, 11.96], max: [40.24, 12.46]}
  - {type: box, min: [46.48, 11.96], max: [50.34, 12.46]}
  - {type: box, min: [24.42, -1], max: [24.92, 2.86]}
  - {type: box, min: [24.42, 9.1], max: [24.92, 11.96]}
  - {type: box, min: [-1, 24.42], max: [2.86, 24.92]}
  - {type: box, min: [9.1, 24.42], max: [11.96, 24.92]}
  - {type: box, min: [24.42, 11.96], max: [24.92, 15.32]}
  - {type: box, min: [24.42, 21.56], max: [24.92, 24.42]}
  - {type: box, min: [11.96, 24.42], max: [15.32, 24.92]}
  - {type: box, min: [21.56, 24.42], max: [24.42, 24.92]}
  - {type: box, min: [24.42, 24.42], max: [24.92, 27.78]}
  - {type: box, min: [24.42, 34.02], max: [24.92, 36.88]}
  - {type: box, min: [24.42, 24.42], max: [27.78, 24.92]}
  - {type: box, min: [34.02, 24.42], max: [36.88, 24.92]}
  - {type: box, min: [24.42, 36.88], max: [24.92, 40.24]}
  - {type: box, min: [24.42, 46.48], max: [24.92, 50.34]}
  - {type: box, min: [36.88, 24.42], max: [40.24, 24.92]}
  - {type: box, min: [46.48, 24.42], max: [50.34, 24.92]}
  - {type: box, min: [36.88, -1], max: [37.38, 2.86]}
  - {type: box, min: [36.88, 9.1], max: [37.38, 11.96]}
  - {type: box, min: [-1, 36.88], max: [2.86, 37.38]}
  - {type: box, min: [9.1, 36.88], max: [11.96, 37.38]}
  - {type: box, min: [36.88, 11.96], max: [37.38, 15.32]}
  - {type: box, min: [36.88, 21.56], max: [37.38, 24.42]}
  - {type: box, min: [11.96, 36.88], max: [15.32, 37.38]}
  - {type: box, min: [21.56, 36.88], max: [24.42, 37.38]}
  - {type: box, min: [36.88, 24.42], max: [37.38, 27.78]}
  - {type: box, min: [36.88, 34.02], max: [37.38, 36.88]}
  - {type: box, min: [24.42, 36.88], max: [27.78, 37.38]}
  - {type: box, min: [34.02, 36.88], max: [36.88, 37.38]}
  - {type: box, min: [36.88, 36.88], max: [37.38, 40.24]}
  - {type: box, min: [36.88, 46.48], max: [37.38, 50.34]}
  - {type: box, min: [36.88, 36.88], max: [40.24, 37.38]}
  - {type: box, min: [46.48, 36.88], max: [50.34, 37.38]}
agents:
  - {id: 1, start: [7.15, 4.29], goal: [44.53, 38.81]}
  - {id: 2, start: [7.15, 7.15], goal: [41.67, 44.53]}
  - {id: 3, start: [47.39, 47.39], goal: [1.43, 7.15]}
