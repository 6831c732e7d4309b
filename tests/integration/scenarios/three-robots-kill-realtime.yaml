# Robustness test scenario in real time (Run.LauncherAgentKilledRealTime,
# Run.LauncherKilledRealTime): three-robots-kill.yaml with steps of 0.1 s, and enough of them
# (30 s of wall clock) that a kill after the first lines lands mid-run, and the world drops
# the robot with many steps still to go.
name: three-robots-kill-realtime
seed: 11
steps: 300
step_duration: 0.1
substeps: 10
no_go_radius: 2.0
planner:
  mode: centralised
  method: eets
  lookahead: 3
  turn_rate_options: 3
  max_step_multiplier: 4
  objective: min_eig
robots:
  - id: r1
    pose: [0.0, 0.0, 0.0]
    speed: 1.0
    max_turn_rate: 0.6
    sensor: {fov: 3.141592653589793, range: 20.0, bearing_sigma: 0.05}
  - id: r2
    pose: [0.0, 15.0, 0.0]
    speed: 1.2
    max_turn_rate: 0.5
    sensor: {fov: 2.5, range: 18.0, bearing_sigma: 0.04}
  - id: r3
    pose: [0.0, -10.0, 0.3]
    speed: 0.8
    max_turn_rate: 0.7
    sensor: {fov: 3.141592653589793, range: 20.0, bearing_sigma: 0.06}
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
