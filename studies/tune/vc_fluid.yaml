kind: study
name: tune-vc-fluid
description: >
  Tune the nominal viscosity nu0 of the viscous coupling's fluid (O-VC-O, thesis 6.3.3.1):
  maximise the mean maximum drawbar pull over clay, loam and sand (tyres at 1 bar) while
  the understeer gradient of a 40 km/h ramp steer on clay (quasi-steady samples, 0.5-3 m/s^2)
  shows no more oversteer than -5.6 deg/g (the library fluids give -5.55 (A) to -5.64 (D); at
  75 km/h on clay the vehicle slides from the start of the ramp and has no quasi-steady
  gradient).
  The fluid is fluid A with nu0 free on a log scale from 3,000 to 10,000,000 cSt; the
  search starts at fluid A's nu0, and the thesis's fluids A-D are evaluated on the same
  objective for comparison (the first trial takes fluid A's computed cases). The towing force
  grows at 1000 N/s (the thesis's 500 N/s changes the maximum pull by 0.2 % on clay and
  halves the test time). Run with: awdcli tune studies/tune/vc_fluid.yaml --out
  runs/tune-vc-fluid --jobs 2
base:
  vehicle: defender110
  soil: clay
  layout: O-VC-O
  fluid: A
  manoeuvre: {type: drawbar_pull, towing_force_rate_N_per_s: 1000.0}
  overrides:
    vehicle.tyre.inflation_pressure_front_bar: 1.0
    vehicle.tyre.inflation_pressure_rear_bar: 1.0
matrix:
  soil: [clay, loam, sand, clay]
  manoeuvre:
    - {type: drawbar_pull, towing_force_rate_N_per_s: 1000.0}
    - {type: drawbar_pull, towing_force_rate_N_per_s: 1000.0}
    - {type: drawbar_pull, towing_force_rate_N_per_s: 1000.0}
    - {type: ramp_steer}
zip: [[soil, manoeuvre]]
tune:
  variables:
    - {path: fluids.centre.nominal_viscosity_m2_per_s, low: 0.003, high: 10.0, scale: log}
  objectives:
    - {metric: max_drawbar_pull_N, goal: maximize, reduce: mean, where: {manoeuvre_type: drawbar_pull}}
  constraints:
    - {metric: understeer_gradient_deg_per_g, min: -5.6, max: 0.0, where: {manoeuvre_type: ramp_steer}}
  start:
    - {fluids.centre.nominal_viscosity_m2_per_s: 1.0}   # fluid A's nu0: the search starts at the best library fluid
  references:
    A: {fluid: A}
    B: {fluid: B}
    C: {fluid: C}
    D: {fluid: D}
  sampler: {startup_trials: 4}
  budget: {trials: 14, wall_time_s: 720, seed: 15}
