# Sixteen capsule-shaped differential-drive bases swap places across a room with four pillars: each 1.2 m long and
# 0.5 m wide (caps of radius 0.25 on a 0.7 m segment), lying along its heading and turning with it; at most 1 m/s
# and 2 rad/s, accelerations of at most 1 m/s^2 and 4 rad/s^2, and reverse allowed. Each starts facing its goal.
# The safety filter keeps each body's whole sweep, its turn included, within its share of every gap.
name: capsule-unicycles-room
dimension: 2
workspace: {min: [-11, -11], max: [11, 11]}
run: {dt: 0.05, duration: 240}
obstacles:
  - {type: circle, center: [3.5, 3.5], radius: 1}
  - {type: circle, center: [-3.5, 3.5], radius: 1}
  - {type: circle, center: [3.5, -3.5], radius: 1}
  - {type: circle, center: [-3.5, -3.5], radius: 1}
  - {type: wall, point: [0, 11], normal: [0, -1]}
  - {type: wall, point: [0, -11], normal: [0, 1]}
  - {type: wall, point: [11, 0], normal: [-1, 0]}
  - {type: wall, point: [-11, 0], normal: [1, 0]}
agent_defaults:
  shape: {type: capsule, radius: 0.25, length: 0.7}
  delta: 0.6
  max_speed: 1.0
  prf: {kind: attractor, kg: 0.5, max_speed: 1.0}
  dynamics: {model: unicycle, max_acceleration: 1.0, max_turn_rate: 2.0, max_angular_acceleration: 4.0, reverse: true}
agents:
  - {id: 1, start: [8.0000, 0.0000], goal: [-8.0000, -0.0000], dynamics: {heading: -3.1416}}
  - {id: 2, start: [7.3910, 3.0615], goal: [-7.3910, -3.0615], dynamics: {heading: -2.7489}}
  - {id: 3, start: [5.6569, 5.6569], goal: [-5.6569, -5.6569], dynamics: {heading: -2.3562}}
  - {id: 4, start: [3.0615, 7.3910], goal: [-3.0615, -7.3910], dynamics: {heading: -1.9635}}
  - {id: 5, start: [0.0000, 8.0000], goal: [-0.0000, -8.0000], dynamics: {heading: -1.5708}}
  - {id: 6, start: [-3.0615, 7.3910], goal: [3.0615, -7.3910], dynamics: {heading: -1.1781}}
  - {id: 7, start: [-5.6569, 5.6569], goal: [5.6569, -5.6569], dynamics: {heading: -0.7854}}
  - {id: 8, start: [-7.3910, 3.0615], goal: [7.3910, -3.0615], dynamics: {heading: -0.3927}}
  - {id: 9, start: [-8.0000, 0.0000], goal: [8.0000, -0.0000], dynamics: {heading: -0.0000}}
  - {id: 10, start: [-7.3910, -3.0615], goal: [7.3910, 3.0615], dynamics: {heading: 0.3927}}
  - {id: 11, start: [-5.6569, -5.6569], goal: [5.6569, 5.6569], dynamics: {heading: 0.7854}}
  - {id: 12, start: [-3.0615, -7.3910], goal: [3.0615, 7.3910], dynamics: {heading: 1.1781}}
  - {id: 13, start: [-0.0000, -8.0000], goal: [0.0000, 8.0000], dynamics: {heading: 1.5708}}
  - {id: 14, start: [3.0615, -7.3910], goal: [-3.0615, 7.3910], dynamics: {heading: 1.9635}}
  - {id: 15, start: [5.6569, -5.6569], goal: [-5.6569, 5.6569], dynamics: {heading: 2.3562}}
  - {id: 16, start: [7.3910, -3.0615], goal: [-7.3910, 3.0615], dynamics: {heading: 2.7489}}
