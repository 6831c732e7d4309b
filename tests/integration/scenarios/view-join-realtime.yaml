# Integration-test scenario of vantage_view in real time (View.JoinRealTime): 80 steps of
# 0.1 s (8 s), long enough for a viewer to join the run in progress; under the view feed's
# history of 256 lines, so that one gets every line.
name: view-join-rt
seed: 3
steps: 80
step_duration: 0.1
substeps: 10
no_go_radius: 2.0
planner: {mode: centralised, method: eets, lookahead: 3, turn_rate_options: 3}
robots:
  - {id: r1, pose: [0, 0, 0], speed: 1.0, max_turn_rate: 0.6, sensor: {fov: 3.141592653589793, range: 20.0, bearing_sigma: 0.05}}
  - {id: r2, pose: [0, 15, 0], speed: 1.0, max_turn_rate: 0.6, sensor: {fov: 3.141592653589793, range: 20.0, bearing_sigma: 0.05}}
targets:
  - {id: t1, position: [10, 5], estimate: [9, 6], information: [[1.0, 1.4142135623730951], [1.4142135623730951, 4.0]]}
  - {id: t2, position: [18, 12], estimate: [19, 11], information: [[1.0, 1.0], [1.0, 4.0]]}
