# Integration-test scenario (runs.cmake, RealTime.NegotiationCutShort): eight-robots-short.yaml
# with 20 ms steps, so that in real time coordinated negotiations stop at their deadline.

name: eight-robots-cut-short
seed: 37
steps: 10                      # T
step_duration: 0.02
substeps: 10                   # Delta
no_go_radius: 2.0              # [m] around every target estimate

planner:
  mode: decentralised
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
    pose: [32.1, 22.9, -2.22]
    speed: 1.5
    max_turn_rate: 0.4
    sensor: {fov: 4.71238898038469, range: 15.0, bearing_sigma: 0.1}
  - id: r3                     # surveyor
    pose: [12.3, 24.2, -1.15]
    speed: 0.6
    max_turn_rate: 1.0
    sensor: {fov: 1.5707963267948966, range: 25.0, bearing_sigma: 0.02}
  - id: r4                     # generalist
    pose: [-3.0, 15.4, -0.35]
    speed: 1.0
    max_turn_rate: 0.6
    sensor: {fov: 3.141592653589793, range: 20.0, bearing_sigma: 0.05}
  - id: r5                     # generalist
    pose: [-4.8, 1.7, 0.21]
    speed: 1.0
    max_turn_rate: 0.6
    sensor: {fov: 3.141592653589793, range: 20.0, bearing_sigma: 0.05}
  - id: r6                     # scout
    pose: [7.9, -8.9, 0.92]
    speed: 1.5
    max_turn_rate: 0.4
    sensor: {fov: 4.71238898038469, range: 15.0, bearing_sigma: 0.1}
  - id: r7                     # surveyor
    pose: [27.7, -10.2, 1.99]
    speed: 0.6
    max_turn_rate: 1.0
    sensor: {fov: 1.5707963267948966, range: 25.0, bearing_sigma: 0.02}
  - id: r8                     # generalist
    pose: [43.0, -1.4, 2.79]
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
