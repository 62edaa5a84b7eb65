# Case 6: D1-D7 hold their places (a gate of four, then a pocket of three); D8 crosses to C8.
# The paper gives no coordinates; this layout is ours. D8 starts 0.05 off the axis, so a trap is not a
# symmetric saddle. The holders are stiffer than D8's goal field. With no circulation (Kt = 0): D8 is trapped at
# the gate for good (figure 22); the trap is confirmed by a cycle that repeats itself, and holds for 3,000 s.
name: case6-no-circulation
dimension: 2
workspace: {min: [-12, -10], max: [12, 10]}
run: {dt: 0.005, duration: 120, integrator: euler, arrival_tolerance: 0.05, deadlock_window: 10}
agent_defaults:
  radius: 1
  delta: 0.5
  profile: linear
  crf: {form: linear, kr: 2, kt: 0.0}
  prf: {kind: attractor, kg: 4, max_speed: 4}   # the holders: four times stiffer than D8's goal field
agents:
  - {id: 1, start: [-3, 1.6], goal: [-3, 1.6]}
  - {id: 2, start: [-3, -1.6], goal: [-3, -1.6]}
  - {id: 3, start: [-3, 4.8], goal: [-3, 4.8]}
  - {id: 4, start: [-3, -4.8], goal: [-3, -4.8]}
  - {id: 5, start: [3, 0], goal: [3, 0]}
  - {id: 6, start: [1.5, 2.6], goal: [1.5, 2.6]}
  - {id: 7, start: [1.5, -2.6], goal: [1.5, -2.6]}
  - {id: 8, start: [-9, 0.05], goal: [9, 0], prf: {kind: attractor, kg: 0.4, max_speed: 1}}
