# The ROS 2 mirror's test scene: four discs cross past a disc, a box and a triangle.
name: ros2-mirror
dimension: 2
workspace: {min: [-10, -10], max: [10, 10]}
run: {dt: 0.01, duration: 40}
agent_defaults: {radius: 0.5, delta: 0.8}
obstacles:
  - {type: circle, center: [0, 0], radius: 1.2}
  - {type: box, min: [-7, 5], max: [-5, 7]}
  - {type: polygon, vertices: [[5, -7], [7, -7], [6, -5]]}
agents:
  - {id: 1, start: [-6, 0], goal: [6, 0.5]}
  - {id: 2, start: [6, 0], goal: [-6, -0.5]}
  - {id: 3, start: [0, -6], goal: [0.5, 6]}
  - {id: 4, start: [0, 6], goal: [-0.5, -6]}
