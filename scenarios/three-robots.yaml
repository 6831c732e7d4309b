# Three identical robots, three stationary targets: the reference layout (default.yaml)
# with a third robot below the others and a third target to the south-east.
# t1 and t2 carry the paper's priors; t3's prior is made up in the same spirit
# (information [[2, -0.5], [-0.5, 1]]: eigenvalues 0.7929 / 2.2071, determinant 1.75).
# Schema: docs/scenario.md. Units: metres, seconds, radians.

name: three-robots-three-targets
seed: 11
steps: 80                      # T
step_duration: 1.0             # tau [s]
substeps: 10                   # Delta
no_go_radius: 2.0              # [m] around every target estimate

planner:
  mode: centralised
  method: eets
  lookahead: 3                 # N: the exhaustive search visits 3^(3*3) = 19683 leaves
  turn_rate_options: 3         # N_omega
  max_step_multiplier: 4
  objective: min_eig

robots:
  - id: r1
    pose: [0.0, 0.0, 0.0]      # x [m], y [m], heading [rad]
    speed: 1.0                 # [m/s]
    max_turn_rate: 0.6         # [rad/s]
    sensor: {fov: 3.141592653589793, range: 20.0, bearing_sigma: 0.05}
  - id: r2
    pose: [0.0, 15.0, 0.0]
    speed: 1.0
    max_turn_rate: 0.6
    sensor: {fov: 3.141592653589793, range: 20.0, bearing_sigma: 0.05}
  - id: r3
    pose: [0.0, -10.0, 0.3]
    speed: 1.0
    max_turn_rate: 0.6
    sensor: {fov: 3.141592653589793, range: 20.0, bearing_sigma: 0.05}

targets:
  - id: t1
    position: [10.0, 5.0]      # ground truth (simulated world only)
    estimate: [9.0, 6.0]       # prior mean
    information: [[1.0, 1.4142135623730951], [1.4142135623730951, 4.0]]
  - id: t2
    position: [18.0, 12.0]
    estimate: [19.0, 11.0]
    information: [[1.0, 1.0], [1.0, 4.0]]
  - id: t3
    position: [15.0, -6.0]
    estimate: [14.0, -5.0]
    information: [[2.0, -0.5], [-0.5, 1.0]]
