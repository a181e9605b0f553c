name: scalar_lqr
description: "Lesson: scalar LQR, A = 0, B = 1, Q = R = 1, from x0 = 1; the under-gain 0.5, the optimum and the over-gain 3."
A: [[0]]
B: [[1]]
Q: [[1]]
R: [[1]]
x0: [1]
gains:
  - [[0.5]]
  - [[1.0]]
  - [[3.0]]
