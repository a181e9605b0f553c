name: altitude_axis
description: "Lesson: quadrotor altitude axis, m = 1 kg, drag b = 0.1; x = [z, z_dot], u = thrust change; Q = diag(10, 1), R = 1."
A: [[0, 1], [0, -0.1]]
B: [[0], [1]]
Q: [10, 1]
R: [[1]]
