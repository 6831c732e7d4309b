# Heterogeneous team on the reference targets (the paper's priors, as in default.yaml):
#   scout     fast and wide-angle but short-sighted and coarse, turns slowly
#   surveyor  slow and agile, narrow field of view, long range, precise bearings
#   generalist the reference robot of default.yaml
# Schema: docs/scenario.md. Units: metres, seconds, radians.

name: heterogeneous
seed: 23
steps: 80                      # T
step_duration: 1.0             # tau [s]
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
  - id: scout
    pose: [0.0, 0.0, 0.0]      # x [m], y [m], heading [rad]
    speed: 1.5                 # [m/s]
    max_turn_rate: 0.4         # [rad/s]
    sensor:
      fov: 4.71238898038469    # 3*pi/2 (270 degrees)
      range: 15.0
      bearing_sigma: 0.1
  - id: surveyor
    pose: [0.0, 15.0, -0.3]
    speed: 0.6
    max_turn_rate: 1.0
    sensor:
      fov: 1.5707963267948966  # pi/2 (90 degrees)
      range: 25.0
      bearing_sigma: 0.02
  - id: generalist
    pose: [-3.0, 7.5, 0.0]
    speed: 1.0
    max_turn_rate: 0.6
    sensor:
      fov: 3.141592653589793   # pi (180 degrees, the paper's -90..+90)
      range: 20.0
      bearing_sigma: 0.05

targets:
  - id: t1
    position: [10.0, 5.0]
    estimate: [9.0, 6.0]
    information: [[1.0, 1.4142135623730951], [1.4142135623730951, 4.0]]
  - id: t2
    position: [18.0, 12.0]
    estimate: [19.0, 11.0]
    information: [[1.0, 1.0], [1.0, 4.0]]
