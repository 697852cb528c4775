kind: study
name: vc-fluid-tuning
description: >
  Thesis 6.3.3.1, fig. 6.19-6.22: viscous coupling transmission (O-VC-O) filled with the
  silicone fluids A (stiffest) to D (softest), drawbar pull test on clay, loam and sand
  (tyres at 1 bar). Expected: fluid A approaches the locked centre differential O-L-O, fluid D
  rear-wheel drive; the coupling may hump when the rear tyres reach full slip. At full slip
  the load is held for 60 s at 90 % of the pull reached, so that the coupling heats, may hump
  and the vehicle recovers traction (lines ~7509-7537). Rate against
  the layouts with: awdcli compare runs/layouts-traction runs/vc-fluid-tuning
  --metric max_drawbar_pull_N --reference layout=O-L-O --group-by soil
base:
  vehicle: defender110
  soil: clay
  layout: O-VC-O
  manoeuvre: {type: drawbar_pull, hold_s: 60.0, hold_fraction: 0.9}
  overrides:
    vehicle.tyre.inflation_pressure_front_bar: 1.0
    vehicle.tyre.inflation_pressure_rear_bar: 1.0
matrix:
  soil: [clay, loam, sand]
  fluid: [A, B, C, D]
ratings:
  - {metric: max_drawbar_pull_N, reference: {fluid: A}, group_by: [soil]}
figures:
  - ratings
  - drawbar_pull_slip
  - tractive_efficiency
  - {type: time_history, channels: [slip_FL, slip_RL, device_torque_centre_Nm, device_core_temp_centre_C, device_mode_centre]}
