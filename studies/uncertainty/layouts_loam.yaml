kind: study
name: layouts-loam-uncertainty
description: >
  The seven drivetrain layouts of thesis 6.3.1 (fig. 6.12, 6.13) in the drawbar pull test on
  wet loam (appendix A.3), with the loam's sinkage modulus kphi, cohesion c and friction angle
  phi scattered as bevameter and shear-box fits scatter (spreads in docs/uncertainty.md).
  Saltelli design (base count 4, 20 cases per layout, 140 in all): percentiles of every metric,
  the probability of go (maximum drawbar pull above 0.3 times the vehicle's weight), the
  probability that each layout beats the locked centre differential O-L-O, Sobol' indices
  and mobility maps over c and phi.  The load vehicle's capacity starts at 20-45 % of each
  layout's nominal maximum pull, below the peak of its tractive efficiency, and stops
  growing while the vehicle's inertia force exceeds 1.5 % of it (the thesis studies: 1 %):
  about 20 % less simulated time, the maximum drawbar pull within 0.03 % of the 1 % test for
  the four-wheel-drive layouts with a locking or locked centre and 2 % lower for O-O-O
  (docs/uncertainty.md).
base:
  vehicle: defender110
  soil: loam
  layout: O-L-O
  manoeuvre: {type: drawbar_pull, towing_force_rate_N_per_s: 1000, settle_time_s: 1.0, inertia_limit: 0.015}
  overrides:
    vehicle.tyre.inflation_pressure_front_bar: 1.0
    vehicle.tyre.inflation_pressure_rear_bar: 1.0
matrix:
  layout: [O-O-O, O-L-O, O-VC-O, O-SS-O, O-SC-O, FWD, RWD]
  manoeuvre.initial_towing_force_N: [4500, 3000, 3000, 3000, 3000, 1500, 2000]
zip: [[layout, manoeuvre.initial_towing_force_N]]
metrics: [default]
ratings:
  - {metric: max_drawbar_pull_N, reference: {layout: O-L-O}}
sample:
  design: saltelli
  n: 4
  seed: 16
  parameters:
    # Bekker frictional modulus: lognormal, coefficient of variation 10 % (bevameter fits)
    soil.kphi_N_per_cm_n2: {dist: lognormal, median: 6.0, cv: 0.10}
    # cohesion: 2.3 N/cm^2 = 23 kPa, standard deviation 3.5 kPa (15 %), not below 0
    soil.cohesion_N_per_cm2: {dist: truncnormal, mean: 23.0, std: 3.5, low: 0.0, unit: kPa}
    # internal friction angle: 25 deg, standard deviation 2 deg
    soil.friction_angle_deg: {dist: normal, mean: 25.0, std: 2.0}
  go:
    - "max_drawbar_pull_N > 0.3 W"
  robustness:
    - {metric: max_drawbar_pull_N, reference: {layout: O-L-O}, better: higher}
    - {metric: max_tractive_efficiency, reference: {layout: O-L-O}, better: higher}
  figures:
    - {type: rating_bars, metric: max_drawbar_pull_N}
    - {type: rating_bars, metric: max_tractive_efficiency, name: rating_bars_efficiency}
    - {type: go_probability}
    - {type: uncertainty_bars, metric: max_drawbar_pull_N}
    - {type: sobol, metric: max_drawbar_pull_N}
    - {type: sobol, metric: max_tractive_efficiency, name: sobol_efficiency}
    - {type: tornado, metric: max_drawbar_pull_N}
    - {type: mobility_map, x: soil.cohesion_N_per_cm2, y: soil.friction_angle_deg, z: go}
    - {type: mobility_map, x: soil.cohesion_N_per_cm2, y: soil.friction_angle_deg, z: max_drawbar_pull_N,
       name: mobility_map_pull}
