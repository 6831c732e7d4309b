# Sixteen heterogeneous robots, eight targets. Planned coordinated by default (the agents negotiate in turn): the exact
# centralised search has 27^16 = 8e22 joint plans per step, beyond the exact-search budget (1e9,
# docs/model.md section 6), so `--mode centralised` needs a time budget per plan
# (`vantage run --plan-budget SECONDS`, `vantage plan --deadline SECONDS`).
# Robots (r1, r2, ...) cycle through three kinds, as in heterogeneous.yaml: generalist (speed 1,
# turn 0.6 rad/s, fov pi, range 20, sigma 0.05), scout (1.5, 0.4, 3*pi/2, 15, 0.1), surveyor (0.6, 1.0,
# pi/2, 25, 0.02), generalist. They start on an ellipse around the targets, heading inwards, and
# cross the field between the no-go discs (2 m) around the target estimates.
# Schema: docs/scenario.md. Units: metres, seconds, radians.

name: sixteen-robots
seed: 41
steps: 80                      # T
step_duration: 1.0             # tau [s]
substeps: 10                   # Delta
no_go_radius: 2.0              # [m] around every target estimate

planner:
  mode: coordinated          # or decentralised; centralised needs a time budget (above)
  method: eets
  # One warm pass per step: each robot in turn best-responds to the others' plans, starting
  # from the step before's (docs/model.md section 6, "Coordinated"), so the descent carries on
  # across steps. 16 turns per step, about 18 ms per step over DDS on 2 cores; the default
  # 4 rounds take about 55 turns (27 ms) for a final J about 10 % higher (README, "Benchmarks").
  coordination_rounds: 0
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
    pose: [40.0, 18.5, -2.62]
    speed: 1.5
    max_turn_rate: 0.4
    sensor: {fov: 4.71238898038469, range: 15.0, bearing_sigma: 0.1}
  - id: r3                     # surveyor
    pose: [32.1, 22.9, -2.22]
    speed: 0.6
    max_turn_rate: 1.0
    sensor: {fov: 1.5707963267948966, range: 25.0, bearing_sigma: 0.02}
  - id: r4                     # generalist
    pose: [22.4, 24.9, -1.7]
    speed: 1.0
    max_turn_rate: 0.6
    sensor: {fov: 3.141592653589793, range: 20.0, bearing_sigma: 0.05}
  - id: r5                     # generalist
    pose: [12.3, 24.2, -1.15]
    speed: 1.0
    max_turn_rate: 0.6
    sensor: {fov: 3.141592653589793, range: 20.0, bearing_sigma: 0.05}
  - id: r6                     # scout
    pose: [3.4, 20.9, -0.7]
    speed: 1.5
    max_turn_rate: 0.4
    sensor: {fov: 4.71238898038469, range: 15.0, bearing_sigma: 0.1}
  - id: r7                     # surveyor
    pose: [-3.0, 15.4, -0.35]
    speed: 0.6
    max_turn_rate: 1.0
    sensor: {fov: 1.5707963267948966, range: 25.0, bearing_sigma: 0.02}
  - id: r8                     # generalist
    pose: [-5.9, 8.7, -0.07]
    speed: 1.0
    max_turn_rate: 0.6
    sensor: {fov: 3.141592653589793, range: 20.0, bearing_sigma: 0.05}
  - id: r9                     # generalist
    pose: [-4.8, 1.7, 0.21]
    speed: 1.0
    max_turn_rate: 0.6
    sensor: {fov: 3.141592653589793, range: 20.0, bearing_sigma: 0.05}
  - id: r10                     # scout
    pose: [-0.0, -4.5, 0.52]
    speed: 1.5
    max_turn_rate: 0.4
    sensor: {fov: 4.71238898038469, range: 15.0, bearing_sigma: 0.1}
  - id: r11                     # surveyor
    pose: [7.9, -8.9, 0.92]
    speed: 0.6
    max_turn_rate: 1.0
    sensor: {fov: 1.5707963267948966, range: 25.0, bearing_sigma: 0.02}
  - id: r12                     # generalist
    pose: [17.6, -10.9, 1.44]
    speed: 1.0
    max_turn_rate: 0.6
    sensor: {fov: 3.141592653589793, range: 20.0, bearing_sigma: 0.05}
  - id: r13                     # generalist
    pose: [27.7, -10.2, 1.99]
    speed: 1.0
    max_turn_rate: 0.6
    sensor: {fov: 3.141592653589793, range: 20.0, bearing_sigma: 0.05}
  - id: r14                     # scout
    pose: [36.6, -6.9, 2.44]
    speed: 1.5
    max_turn_rate: 0.4
    sensor: {fov: 4.71238898038469, range: 15.0, bearing_sigma: 0.1}
  - id: r15                     # surveyor
    pose: [43.0, -1.4, 2.79]
    speed: 0.6
    max_turn_rate: 1.0
    sensor: {fov: 1.5707963267948966, range: 25.0, bearing_sigma: 0.02}
  - id: r16                     # generalist
    pose: [45.9, 5.3, 3.08]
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
  - id: t5
    position: [30.0, 16.0]
    estimate: [31.0, 15.0]
    information: [[3.0, 0.5], [0.5, 1.0]]
  - id: t6
    position: [6.0, 18.0]
    estimate: [7.0, 17.0]
    information: [[1.0, -0.6], [-0.6, 2.5]]
  - id: t7
    position: [36.0, -4.0]
    estimate: [35.0, -3.0]
    information: [[2.0, 0.0], [0.0, 0.8]]
  - id: t8
    position: [22.0, 24.0]
    estimate: [21.0, 23.0]
    information: [[1.2, 0.4], [0.4, 1.5]]
