#!/usr/bin/env python3
"""Writes a scene with an N x N grid of hovering drones (until scenes have groups, issue 12).

Usage: tools/make_grid_scene.py N SPACING > scenes/swarm_100.yaml
"""
import sys

n = int(sys.argv[1])
spacing = float(sys.argv[2])
print(f"# {n * n} drones on a {n} x {n} grid, {spacing} m apart, for watching a swarm live and for")
print("# the GUI's frame-rate figure. Written by tools/make_grid_scene.py; do not edit by hand.")
print(f"name: swarm_{n * n}")
print("duration: 20.0")
print("world: {physics_hz: 1000, ground: true, log_hz: 50, wind: {velocity: [0.5, 0, 0], turbulence: 0.2}}")
print("drones:")
half = (n - 1) * spacing / 2
for i in range(n):
    for j in range(n):
        x, y = i * spacing - half, j * spacing - half
        r, g, b = 0.25 + 0.6 * i / max(1, n - 1), 0.3, 0.85 - 0.6 * j / max(1, n - 1)
        model = "crazyflie" if (i + j) % 2 else "seed_quad"
        print(f"  - {{name: d{i}_{j}, model: {model}, position: [{x:g}, {y:g}, 1.5], color: [{r:.2f}, {g:.2f}, {b:.2f}]}}")
print(f"camera: {{mode: fixed, position: [{-1.2 * half - 4:g}, {-1.2 * half - 4:g}, {half + 4:g}], look_at: [0, 0, 1], fov_deg: 60}}")
