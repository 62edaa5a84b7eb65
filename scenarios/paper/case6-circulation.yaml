# Case 6: D1-D7 hold their places (a gate of four, then a pocket of three); D8 crosses to C8.
# The paper gives no coordinates; this layout is ours. D8 starts 0.05 off the axis, so a trap is not a
# symmetric saddle. The holders are stiffer than D8's goal field. With circulation (Kt = 4): D8 gets through and
# D1-D7 return (figure 23). (With Kt = 2 it is held in a stable equilibrium.)
name: case6-circulation
dimension: 2
workspace: {min: [-12, -10], max: [12, 10]}
run: {dt: 0.005, duration: 120, integrator: euler, arrival_tolerance: 0.05, deadlock_window: 10}
agent_defaults:
  radius: 1
  delta: 0.5
  profile: linear
  crf: {form: linear, kr: 2, kt: 4.0}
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
