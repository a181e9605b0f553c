name: mass_spring_damped
description: "Lesson: mass on a spring, m = 1 kg, k = 4 N/m, b = 4 N/(m/s); x = [position, velocity]."
A: [[0, 1], [-4, -4]]
B: [[0], [1]]
