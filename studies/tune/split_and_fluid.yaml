kind: study
name: tune-split-and-fluid
description: >
  Tune the static front:rear torque split of a planetary centre differential together with
  the fluid of a shaft-to-shaft visco-lock LSD at the rear axle (O-O-SS@F:R): two
  objectives, traction (mean maximum drawbar pull on clay and sand, tyres at 1 bar) and
  handling (maximum lateral acceleration of a 40 km/h ramp steer on clay), with the
  quasi-steady understeer gradient kept between -7 and 0 deg/g (at 40 km/h on clay the
  layouts oversteer by about 5-6 deg/g; at 75 km/h the vehicle slides from the start of the
  ramp and has no quasi-steady gradient). The LSD fluid is lsd1 with nu0 free on a
  log scale. NSGA-II searches the trade-off; the thesis's split 30:70 with lsd1 and the
  50:50 split are the references. Run with: awdcli tune studies/tune/split_and_fluid.yaml
  --out runs/tune-split-and-fluid --jobs 2
base:
  vehicle: defender110
  soil: clay
  layout: O-O-SS@30:70
  manoeuvre: {type: drawbar_pull, towing_force_rate_N_per_s: 1000.0}
  overrides:
    vehicle.tyre.inflation_pressure_front_bar: 1.0
    vehicle.tyre.inflation_pressure_rear_bar: 1.0
matrix:
  soil: [clay, sand, clay]
  manoeuvre:
    - {type: drawbar_pull, towing_force_rate_N_per_s: 1000.0}
    - {type: drawbar_pull, towing_force_rate_N_per_s: 1000.0}
    - {type: ramp_steer}
zip: [[soil, manoeuvre]]
tune:
  variables:
    - {path: layout.centre.split_front, name: split_front, low: 0.2, high: 0.6}
    - {path: fluids.rear.nominal_viscosity_m2_per_s, name: rear_lsd_nu0_m2ps, low: 0.003, high: 3.0, scale: log}
  objectives:
    - {metric: max_drawbar_pull_N, name: traction_N, goal: maximize, reduce: mean, where: {manoeuvre_type: drawbar_pull}}
    - {metric: max_lateral_acceleration_mps2, name: handling_mps2, goal: maximize, reduce: mean, where: {manoeuvre_type: ramp_steer}}
  constraints:
    - {metric: understeer_gradient_deg_per_g, min: -7.0, max: 0.0, where: {manoeuvre_type: ramp_steer}}
  start:
    - {split_front: 0.3, rear_lsd_nu0_m2ps: 0.1}
  references:
    "30:70 lsd1": {layout: O-O-SS@30:70}
    "50:50 lsd1": {layout: O-O-SS@50:50}
  sampler: {type: nsga2, population_size: 8}
  budget: {trials: 24, wall_time_s: 2400, seed: 15}
