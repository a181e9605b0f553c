name: scalar_feedback
description: "Lesson: x_dot = a x + b u with a = 2, b = 1 (unstable), stabilised by u = -k x with k = 5."
A: [[2]]
B: [[1]]
gains:
  - [[5]]
