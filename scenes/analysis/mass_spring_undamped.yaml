name: mass_spring_undamped
description: "Lesson: mass on a spring, m = 1 kg, k = 4 N/m, b = 0; x = [position, velocity]."
A: [[0, 1], [-4, 0]]
B: [[0], [1]]
