# Golden: a frame with the GUI panel drawn over it (run --frames --gui-overlay). Two drones;
# a scripted click at t = 0.3 sends the selected one off, a shift-click queues a waypoint, and a
# scripted gain change shows in the panel's sliders and typed values.
name: render_panel
duration: 1.5
world: {physics_hz: 1000, ground: true, wind: {velocity: [0.8, 0, 0]}}
drones:
  - {name: d0, model: seed_quad, position: [0, 0, 1.2], color: [0.9, 0.3, 0.2]}
  - {name: d1, model: crazyflie, position: [1.0, 0.5, 1.0], color: [0.2, 0.5, 0.9]}
events:
  - {t: 0.3, click: [180, 330]}
  - {t: 0.3, click: [300, 250], shift: true}
  - {t: 0.5, set: {drone: d0, field: gains.kp, value: [9, 9, 10]}}
camera: {mode: fixed, position: [-2.0, -5.0, 3.0], look_at: [1.6, 0, 1.0], fov_deg: 60}
