# Four discs swap across a circle: a short run for the lossy-network tests (about 600 steps).
name: lossy-swap
dimension: 2
workspace: {min: [-8, -8], max: [8, 8]}
run: {dt: 0.02, duration: 60}
agent_defaults: {radius: 0.5, delta: 0.8}
agents:
  - {id: 1, start: [4, 0], goal: [-4, 0]}
  - {id: 2, start: [0, 4], goal: [0, -4]}
  - {id: 3, start: [-4, 0], goal: [4, 0]}
  - {id: 4, start: [0, -4], goal: [0, 4]}
