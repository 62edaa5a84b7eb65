# A reproduction, in-process, of the soak's contacts (docs/reliability.md): the soak's state at step 720 around agent
# 117, with the killed agent 109 as a still body that does not react (cooperative: false). 117's saturated PRF
# (0.99 m/s) beats its radial CRF at contact (about 0.5 m/s), and the linear barrier inside contact, without the
# contact guard, would let it press 0.85 m deep. Run: build/world/swirl_sim scenarios/findings/still-body-pressed.yaml --out runs/still
name: still-body-pressed
dimension: 2
workspace: {min: [-30, -30], max: [30, 30]}
run: {dt: 0.05, duration: 6, deadlock_window: 30}
agent_defaults: {radius: 0.5, delta: 0.8}
agents:
  - {id: 109, start: [-1.407045, 1.904777], goal: [29, 1.904877], prf: {kind: constant, velocity: [0.0001, 0]}, cooperative: false}
  - {id: 110, start: [-1.726256, -1.198052], goal: [-8.1, -14.03]}
  - {id: 111, start: [-3.592529, 0.301382], goal: [3.368, -15.846]}
  - {id: 112, start: [-0.234345, -0.670398], goal: [13.106, -9.522]}
  - {id: 113, start: [1.138937, -1.605691], goal: [16.111, 1.693]}
  - {id: 114, start: [0.793230, 0.413693], goal: [10.84, 12.039]}
  - {id: 115, start: [2.051196, 1.238327], goal: [0.0, 16.2]}
  - {id: 116, start: [1.266945, 2.360928], goal: [-10.84, 12.039]}
  - {id: 117, start: [-0.122007, 2.382643], goal: [-16.111, 1.693]}
  - {id: 118, start: [-0.836232, 3.644650], goal: [-13.106, -9.522]}
  - {id: 119, start: [-1.955050, 0.303138], goal: [-3.368, -15.846]}
  - {id: 120, start: [-1.904294, -2.593269], goal: [8.1, -14.03]}
  - {id: 121, start: [-0.294230, -2.207200], goal: [15.407, -5.006]}
  - {id: 122, start: [-0.637502, -3.615099], goal: [14.799, 6.589]}
  - {id: 123, start: [2.384255, -2.371690], goal: [6.589, 14.799]}
  - {id: 124, start: [2.102960, -0.480658], goal: [-5.006, 15.407]}
  - {id: 125, start: [3.397103, 0.290138], goal: [-14.03, 8.1]}
  - {id: 126, start: [2.614076, 3.144559], goal: [-15.846, -3.368]}
  - {id: 127, start: [-2.364457, 3.317418], goal: [-9.522, -13.106]}
  - {id: 128, start: [-2.953161, 1.738100], goal: [1.693, -16.111]}
  - {id: 129, start: [-3.169231, -1.106874], goal: [12.039, -10.84]}
  - {id: 130, start: [-3.470619, -2.566144], goal: [16.2, -0.0]}
  - {id: 131, start: [0.987829, -3.236016], goal: [12.039, 10.84]}
  - {id: 132, start: [2.333357, -4.122099], goal: [1.693, 16.111]}
  - {id: 133, start: [3.529822, -1.378457], goal: [-9.522, 13.106]}
  - {id: 134, start: [3.344531, 1.771604], goal: [-15.846, 3.368]}
  - {id: 135, start: [0.896200, 3.779926], goal: [-14.03, -8.1]}
  - {id: 136, start: [0.034155, 5.108741], goal: [-5.006, -15.407]}
  - {id: 137, start: [-3.892581, 3.254156], goal: [6.589, -14.799]}
  - {id: 138, start: [-5.153376, 0.087394], goal: [14.799, -6.589]}
  - {id: 139, start: [-2.403626, -3.968095], goal: [15.407, 5.006]}
  - {id: 140, start: [-1.236122, -5.102749], goal: [8.1, 14.03]}
  - {id: 141, start: [3.801843, -3.121121], goal: [-3.368, 15.846]}
  - {id: 142, start: [4.875417, -0.413521], goal: [-13.106, 9.522]}
  - {id: 143, start: [4.386797, 2.878967], goal: [-16.111, -1.693]}
  - {id: 144, start: [2.327668, 4.705654], goal: [-10.84, -12.039]}
  - {id: 145, start: [-1.732420, 4.957438], goal: [-0.0, -16.2]}
  - {id: 146, start: [-4.602086, 1.713208], goal: [10.84, -12.039]}
  - {id: 147, start: [-4.828166, -1.552514], goal: [16.111, -1.693]}
  - {id: 148, start: [-4.159252, -3.983403], goal: [13.106, 9.522]}
  - {id: 149, start: [0.483290, -4.826608], goal: [3.368, 15.846]}
  - {id: 150, start: [3.950135, -6.841837], goal: [-8.1, 14.03]}
  - {id: 151, start: [7.513736, -2.441036], goal: [-15.407, 5.006]}
  - {id: 152, start: [10.003602, 4.453861], goal: [-14.799, -6.589]}
  - {id: 153, start: [4.453861, 10.003602], goal: [-6.589, -14.799]}
  - {id: 154, start: [-4.156004, 12.792124], goal: [5.006, -15.407]}
