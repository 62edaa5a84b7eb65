# RVO2's Circle with 64 unicycles, on a circle of radius 32 m (so that the target zones are apart, eq. 3): each is
# bound for the antipodal point and faces it at the start; at most 1 m/s and 2 rad/s, accelerations of at most
# 1 m/s^2 and 4 rad/s^2, never in reverse.
name: unicycle-circle-64
dimension: 2
workspace: {min: [-36, -36], max: [36, 36]}
run: {dt: 0.05, duration: 400}
agent_defaults:
  radius: 0.5
  delta: 1.0
  max_speed: 1.0
  prf: {kind: attractor, kg: 0.5, max_speed: 1.0}
  dynamics: {model: unicycle, max_acceleration: 1.0, max_turn_rate: 2.0, max_angular_acceleration: 4.0, reverse: false}
agents:
  - {id: 1, start: [32.0000, 0.0000], goal: [-32.0000, -0.0000], dynamics: {heading: -3.1416}}
  - {id: 2, start: [31.8459, 3.1365], goal: [-31.8459, -3.1365], dynamics: {heading: -3.0434}}
  - {id: 3, start: [31.3851, 6.2429], goal: [-31.3851, -6.2429], dynamics: {heading: -2.9452}}
  - {id: 4, start: [30.6221, 9.2891], goal: [-30.6221, -9.2891], dynamics: {heading: -2.8471}}
  - {id: 5, start: [29.5641, 12.2459], goal: [-29.5641, -12.2459], dynamics: {heading: -2.7489}}
  - {id: 6, start: [28.2215, 15.0847], goal: [-28.2215, -15.0847], dynamics: {heading: -2.6507}}
  - {id: 7, start: [26.6070, 17.7782], goal: [-26.6070, -17.7782], dynamics: {heading: -2.5525}}
  - {id: 8, start: [24.7363, 20.3006], goal: [-24.7363, -20.3006], dynamics: {heading: -2.4544}}
  - {id: 9, start: [22.6274, 22.6274], goal: [-22.6274, -22.6274], dynamics: {heading: -2.3562}}
  - {id: 10, start: [20.3006, 24.7363], goal: [-20.3006, -24.7363], dynamics: {heading: -2.2580}}
  - {id: 11, start: [17.7782, 26.6070], goal: [-17.7782, -26.6070], dynamics: {heading: -2.1598}}
  - {id: 12, start: [15.0847, 28.2215], goal: [-15.0847, -28.2215], dynamics: {heading: -2.0617}}
  - {id: 13, start: [12.2459, 29.5641], goal: [-12.2459, -29.5641], dynamics: {heading: -1.9635}}
  - {id: 14, start: [9.2891, 30.6221], goal: [-9.2891, -30.6221], dynamics: {heading: -1.8653}}
  - {id: 15, start: [6.2429, 31.3851], goal: [-6.2429, -31.3851], dynamics: {heading: -1.7671}}
  - {id: 16, start: [3.1365, 31.8459], goal: [-3.1365, -31.8459], dynamics: {heading: -1.6690}}
  - {id: 17, start: [0.0000, 32.0000], goal: [-0.0000, -32.0000], dynamics: {heading: -1.5708}}
  - {id: 18, start: [-3.1365, 31.8459], goal: [3.1365, -31.8459], dynamics: {heading: -1.4726}}
  - {id: 19, start: [-6.2429, 31.3851], goal: [6.2429, -31.3851], dynamics: {heading: -1.3744}}
  - {id: 20, start: [-9.2891, 30.6221], goal: [9.2891, -30.6221], dynamics: {heading: -1.2763}}
  - {id: 21, start: [-12.2459, 29.5641], goal: [12.2459, -29.5641], dynamics: {heading: -1.1781}}
  - {id: 22, start: [-15.0847, 28.2215], goal: [15.0847, -28.2215], dynamics: {heading: -1.0799}}
  - {id: 23, start: [-17.7782, 26.6070], goal: [17.7782, -26.6070], dynamics: {heading: -0.9817}}
  - {id: 24, start: [-20.3006, 24.7363], goal: [20.3006, -24.7363], dynamics: {heading: -0.8836}}
  - {id: 25, start: [-22.6274, 22.6274], goal: [22.6274, -22.6274], dynamics: {heading: -0.7854}}
  - {id: 26, start: [-24.7363, 20.3006], goal: [24.7363, -20.3006], dynamics: {heading: -0.6872}}
  - {id: 27, start: [-26.6070, 17.7782], goal: [26.6070, -17.7782], dynamics: {heading: -0.5890}}
  - {id: 28, start: [-28.2215, 15.0847], goal: [28.2215, -15.0847], dynamics: {heading: -0.4909}}
  - {id: 29, start: [-29.5641, 12.2459], goal: [29.5641, -12.2459], dynamics: {heading: -0.3927}}
  - {id: 30, start: [-30.6221, 9.2891], goal: [30.6221, -9.2891], dynamics: {heading: -0.2945}}
  - {id: 31, start: [-31.3851, 6.2429], goal: [31.3851, -6.2429], dynamics: {heading: -0.1963}}
  - {id: 32, start: [-31.8459, 3.1365], goal: [31.8459, -3.1365], dynamics: {heading: -0.0982}}
  - {id: 33, start: [-32.0000, 0.0000], goal: [32.0000, -0.0000], dynamics: {heading: -0.0000}}
  - {id: 34, start: [-31.8459, -3.1365], goal: [31.8459, 3.1365], dynamics: {heading: 0.0982}}
  - {id: 35, start: [-31.3851, -6.2429], goal: [31.3851, 6.2429], dynamics: {heading: 0.1963}}
  - {id: 36, start: [-30.6221, -9.2891], goal: [30.6221, 9.2891], dynamics: {heading: 0.2945}}
  - {id: 37, start: [-29.5641, -12.2459], goal: [29.5641, 12.2459], dynamics: {heading: 0.3927}}
  - {id: 38, start: [-28.2215, -15.0847], goal: [28.2215, 15.0847], dynamics: {heading: 0.4909}}
  - {id: 39, start: [-26.6070, -17.7782], goal: [26.6070, 17.7782], dynamics: {heading: 0.5890}}
  - {id: 40, start: [-24.7363, -20.3006], goal: [24.7363, 20.3006], dynamics: {heading: 0.6872}}
  - {id: 41, start: [-22.6274, -22.6274], goal: [22.6274, 22.6274], dynamics: {heading: 0.7854}}
  - {id: 42, start: [-20.3006, -24.7363], goal: [20.3006, 24.7363], dynamics: {heading: 0.8836}}
  - {id: 43, start: [-17.7782, -26.6070], goal: [17.7782, 26.6070], dynamics: {heading: 0.9817}}
  - {id: 44, start: [-15.0847, -28.2215], goal: [15.0847, 28.2215], dynamics: {heading: 1.0799}}
  - {id: 45, start: [-12.2459, -29.5641], goal: [12.2459, 29.5641], dynamics: {heading: 1.1781}}
  - {id: 46, start: [-9.2891, -30.6221], goal: [9.2891, 30.6221], dynamics: {heading: 1.2763}}
  - {id: 47, start: [-6.2429, -31.3851], goal: [6.2429, 31.3851], dynamics: {heading: 1.3744}}
  - {id: 48, start: [-3.1365, -31.8459], goal: [3.1365, 31.8459], dynamics: {heading: 1.4726}}
  - {id: 49, start: [-0.0000, -32.0000], goal: [0.0000, 32.0000], dynamics: {heading: 1.5708}}
  - {id: 50, start: [3.1365, -31.8459], goal: [-3.1365, 31.8459], dynamics: {heading: 1.6690}}
  - {id: 51, start: [6.2429, -31.3851], goal: [-6.2429, 31.3851], dynamics: {heading: 1.7671}}
  - {id: 52, start: [9.2891, -30.6221], goal: [-9.2891, 30.6221], dynamics: {heading: 1.8653}}
  - {id: 53, start: [12.2459, -29.5641], goal: [-12.2459, 29.5641], dynamics: {heading: 1.9635}}
  - {id: 54, start: [15.0847, -28.2215], goal: [-15.0847, 28.2215], dynamics: {heading: 2.0617}}
  - {id: 55, start: [17.7782, -26.6070], goal: [-17.7782, 26.6070], dynamics: {heading: 2.1598}}
  - {id: 56, start: [20.3006, -24.7363], goal: [-20.3006, 24.7363], dynamics: {heading: 2.2580}}
  - {id: 57, start: [22.6274, -22.6274], goal: [-22.6274, 22.6274], dynamics: {heading: 2.3562}}
  - {id: 58, start: [24.7363, -20.3006], goal: [-24.7363, 20.3006], dynamics: {heading: 2.4544}}
  - {id: 59, start: [26.6070, -17.7782], goal: [-26.6070, 17.7782], dynamics: {heading: 2.5525}}
  - {id: 60, start: [28.2215, -15.0847], goal: [-28.2215, 15.0847], dynamics: {heading: 2.6507}}
  - {id: 61, start: [29.5641, -12.2459], goal: [-29.5641, 12.2459], dynamics: {heading: 2.7489}}
  - {id: 62, start: [30.6221, -9.2891], goal: [-30.6221, 9.2891], dynamics: {heading: 2.8471}}
  - {id: 63, start: [31.3851, -6.2429], goal: [-31.3851, 6.2429], dynamics: {heading: 2.9452}}
  - {id: 64, start: [31.8459, -3.1365], goal: [-31.8459, 3.1365], dynamics: {heading: 3.0434}}
