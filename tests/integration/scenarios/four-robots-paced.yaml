# Integration-test scenario for the paced secured start (security.cmake): the shipped
# four-robots.yaml, 20 steps of 0.2 s (4 s of wall clock in real time).
# Four heterogeneous robots, four targets (t1..t3 of three-robots.yaml, t4 to the east).
# Centralised EETS: 27^4 = 5.3e5 joint plans per step, well inside the exact-search budget (1e9,
# docs/model.md section 6).
# Robots (r1, r2, ...) cycle through three kinds, as in heterogeneous.yaml: generalist (speed 1,
# turn 0.6 rad/s, fov pi, range 20, sigma 0.05), scout (1.5, 0.4, 3*pi/2, 15, 0.1), surveyor (0.6, 1.0,
# pi/2, 25, 0.02), generalist. They start on an ellipse around the targets, heading inwards, and
# cross the field between the no-go discs (2 m) around the target estimates.
# Schema: docs/scenario.md. Units: metres, seconds, radians.

name: four-robots-paced
seed: 31
steps: 20
step_duration: 0.2
substeps: 10                   # Delta
no_go_radius: 2.0              # [m] around every target estimate

planner:
  mode: centralised
  method: eets
  lookahead: 3                 # N
  turn_rate_options: 3         # N_omega
  max_step_multiplier: 4
  objective: min_eig

robots:
  - id: r1                     # generalist
    pose: [44.8, 12.3, -2.93]
    speed: 1.0
    max_turn_rate: 0.6
    sensor: {fov: 3.141592653589793, range: 20.0, bearing_sigma: 0.05}
  - id: r2                     # scout
    pose: [12.3, 24.2, -1.15]
    speed: 1.5
    max_turn_rate: 0.4
    sensor: {fov: 4.71238898038469, range: 15.0, bearing_sigma: 0.1}
  - id: r3                     # surveyor
    pose: [-4.8, 1.7, 0.21]
    speed: 0.6
    max_turn_rate: 1.0
    sensor: {fov: 1.5707963267948966, range: 25.0, bearing_sigma: 0.02}
  - id: r4                     # generalist
    pose: [27.7, -10.2, 1.99]
    speed: 1.0
    max_turn_rate: 0.6
    sensor: {fov: 3.141592653589793, range: 20.0, bearing_sigma: 0.05}

targets:
  - id: t1
    position: [10.0, 5.0]
    estimate: [9.0, 6.0]
    information: [[1.0, 1.4142135623730951], [1.4142135623730951, 4.0]]
  - id: t2
    position: [18.0, 12.0]
    estimate: [19.0, 11.0]
    information: [[1.0, 1.0], [1.0, 4.0]]
  - id: t3
    position: [15.0, -6.0]
    estimate: [14.0, -5.0]
    information: [[2.0, -0.5], [-0.5, 1.0]]
  - id: t4
    position: [27.0, 3.0]
    estimate: [26.0, 4.0]
    information: [[1.5, 0.3], [0.3, 2.0]]
