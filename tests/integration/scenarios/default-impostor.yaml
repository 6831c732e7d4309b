# Vantage reference scenario: two identical robots localise two stationary targets.
# Schema: docs/scenario.md. Units: metres, seconds, radians.
#
# The target priors (estimate, information) are the ones of the paper "Trajectory Planning
# for Multiple Robots in Bearing-Only Target Localisation":
#   t1: information eigenvalues 0.4384 / 4.5616, determinant 2
#   t2: information eigenvalues 0.6972 / 4.3028, determinant 3

name: two-robots-impostor     # the default scenario, 300 steps of 0.1 s
seed: 7                        # drives every random number of a run (bearing noise)
steps: 300                     # T: long enough for an impostor to join and leave mid-run, lockstep too
step_duration: 0.1             # tau [s]: --realtime runs 30 s
substeps: 10                   # Delta: Euler substeps of the motion model per step (dt = tau / Delta)
no_go_radius: 2.0              # [m]: robots must keep this distance from every target estimate

planner:
  mode: centralised            # centralised (one plan for all robots) | decentralised (each robot alone)
  method: eets                 # eets (exhaustive expansion tree search) | eets+sqp (EETS seeds SQP refinement)
  lookahead: 3                 # N: planning horizon in steps
  turn_rate_options: 3         # N_omega: turn rates tried per step, evenly over [-omega_max, omega_max]
  max_step_multiplier: 4       # largest step multiplier c of the zero-information rule (eq. 17)
  objective: min_eig           # min_eig | logdet | trace_cov

robots:
  - id: r1
    pose: [0.0, 0.0, 0.0]      # initial x [m], y [m], heading [rad] (wrapped into (-pi, pi])
    speed: 1.0                 # constant forward speed v [m/s]
    max_turn_rate: 0.6         # omega_max [rad/s]
    sensor:
      fov: 3.141592653589793   # full angular width [rad]; visible when |bearing| <= fov / 2
      range: 20.0              # maximum range [m]
      bearing_sigma: 0.05      # standard deviation of the bearing noise [rad]
  - id: r2
    pose: [0.0, 15.0, 0.0]
    speed: 1.0
    max_turn_rate: 0.6
    sensor:
      fov: 3.141592653589793
      range: 20.0
      bearing_sigma: 0.05

targets:
  - id: t1
    position: [10.0, 5.0]      # ground truth: used by the simulated world only
    estimate: [9.0, 6.0]       # prior mean x_j(0)
    information: [[1.0, 1.4142135623730951], [1.4142135623730951, 4.0]]   # prior I_j(0), symmetric PD
  - id: t2
    position: [18.0, 12.0]
    estimate: [19.0, 11.0]
    information: [[1.0, 1.0], [1.0, 4.0]]
