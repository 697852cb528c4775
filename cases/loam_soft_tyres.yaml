kind: case
name: loam-soft-tyres
vehicle: defender110          # name, path, or an inline mapping (may use base:)
soil: loam
layout: O-SS-O
fluid: A                      # optional: fluid of every visco unit
manoeuvre: {type: drawbar_pull, speed_kmh: 15, gear: 1}
solver: {method: rk4, step_s: 0.001}
overrides:
  vehicle.tyre.inflation_pressure_front_bar: 1.0
