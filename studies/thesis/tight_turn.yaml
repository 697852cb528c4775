kind: study
name: tight-turn
description: >
  Thesis 6.3.1 (wind-up of a locked centre differential): a tight turn at 8 km/h in first
  gear with the mean road-wheel angle ramped slowly from 0 to 28 deg (1 deg/s; 30 deg would
  turn the inner wheel beyond its 33 deg lock), on clay, loam and sand (tyres at 1 bar), for
  the locked centre O-L-O, the open centre O-O-O and the viscous coupling O-VC-O. The front
  wheels run on larger radii than the rear ones, so a locked centre holds them slower than
  they would roll: they brake, the front shaft torque falls and reverses
  (torque_reversal_steer_deg), the rear shaft carries the difference (bias_torque_Nm grows
  with the steer) and power circulates through the axles (max_circulating_power_W). The open
  centre carries no bias; the coupling a smaller one.
base:
  vehicle: defender110
  soil: clay
  layout: O-L-O
  manoeuvre: {type: ramp_steer, speed_kmh: 8.0, gear: 1, steer_rate_deg_per_s: 1.0,
              final_steer_deg: 28.0, start_time_s: 2.0, duration_s: 32.0}
  overrides:
    vehicle.tyre.inflation_pressure_front_bar: 1.0
    vehicle.tyre.inflation_pressure_rear_bar: 1.0
matrix:
  soil: [clay, loam, sand]
  layout: [O-L-O, O-O-O, O-VC-O]
metrics: [devices]
figures:
  - {type: time_history, group_by: [soil],
     channels: [steer_deg, shaft_torque_front_prop_Nm, shaft_torque_rear_prop_Nm, speed_kmh]}
