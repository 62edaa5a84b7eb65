# The antipodal circle: 3 discs on a circle of radius 3.900000 m, each bound for the opposite point.

name: circle-3-seed1
dimension: 2
workspace: {min: [-7.5, -7.5], max: [7.5, 7.5]}
run: {dt: 0.01, duration: 59}
agent_defaults:
  radius: 0.5
  delta: 0.8
agents:
  - {id: 1, start: [-1.930052, 3.388938], goal: [1.930052, -3.388938]}
  - {id: 2, start: [-1.96988, -3.365943], goal: [1.96988, 3.365943]}
  - {id: 3, start: [3.899932, -0.022995], goal: [-3.899932, 0.022995]}
