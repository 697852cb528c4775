kind: vehicle
# 1996 Land Rover Defender 110 Station Wagon: the reference vehicle of the thesis, appendix A.1.
# Values from appendix A unless a comment says "choice" (the thesis gives no value or the
# figure is lost); thesis units are kept where the field name says so.
name: defender110
description: 1996 Land Rover Defender 110 Station Wagon (5+4 seats, 5 doors), 205R16 tyres
notes:
  - "mass: axle loads 1200/1750 kg (gross 2950 kg, 40:60) and unsprung masses per beam axle kept; sprung mass derived 2519.93 kg (listed 2709.9 kg not used)"
  - "inertia: products of inertia read in printed order Ixy -6.519, Ixz 45.04, Iyz -1.106 kg m^2; initial pitch (lost) 0"
  - "suspension: damper curves (figure A.3 lost) piecewise linear through +4 kN at +1 m/s and -7 kN at -1 m/s, same front and rear"
  - "tyre: load-deflection law c_z = 1000 (a1 + b1 (p/p_max)^b3) N/m, rim bottoming at a2 mm with b2 kN/m (law not printed in the thesis)"
  - "steering: full Ackermann, lock 33 deg from the 6.4 m turning radius; no steering ratio given"
  - "aero, brakes, clutch, gear/transfer/final-drive efficiencies, engine friction and governed speed 4600 rpm: not in the thesis, chosen values"
  - "engine: torque curve (figure A.4 lost) through 300 N m @ 1950 rpm and 229.6 N m @ 4200 rpm (101 kW)"

general:                         # A.1.1
  model: Land Rover Defender 110 Station Wagon 1996
  unladen_mass_kg: 1923
  towing_unbraked_kg: 750
  towing_overrun_kg: 3500
  towing_coupled_kg: 4000
  ground_clearance_mm: 215
  approach_angle_deg: 50
  departure_angle_deg: 35
  min_turning_radius_m: 6.4
  max_speed_kmh: 145
  wading_depth_mm: 500

dimensions:                      # A.1.2, converted from mm
  wheelbase_m: 2.794
  track_front_m: 1.486
  track_rear_m: 1.486
  overall_length_m: 4.599
  width_m: 1.790
  height_m: 1.993                # with 205 tyres
  # Choice (6.2.1 "the drawbar hitch was set at a low level to minimise load transfer"; no
  # height given): at the rear hub height, 0.9 m behind the rear axle.
  hitch_height_m: 0.376
  hitch_behind_rear_axle_m: 0.9

mass:                            # A.1.3-A.1.5
  # Mass reading (choice): the listed sprung mass (2709.9 kg) plus the listed unsprung masses
  # exceeds the gross 2950 kg. Kept: the laden axle loads 1200/1750 kg (gross 2950 kg, 40:60)
  # and the unsprung masses read per live beam axle (wheels included). Derived: sprung mass
  # 2950 - 218.82 - 211.25 = 2519.93 kg, its C.G. placed so the axle loads hold.
  front_axle_load_kg: 1200
  rear_axle_load_kg: 1750
  front_axle_kerb_load_kg: 1026
  rear_axle_kerb_load_kg: 1029
  unsprung_mass_front_kg: 218.82
  unsprung_mass_rear_kg: 211.25
  sprung_mass_listed_kg: 2709.9  # reference only

inertia:                         # A.1.3, body axes x forward, y left, z up
  Ixx_kgm2: 1170
  Iyy_kgm2: 4511
  Izz_kgm2: 4803
  # Reading: the OCR lost the subscripts of the products of inertia; taken in printed order.
  Ixy_kgm2: -6.519
  Ixz_kgm2: 45.04
  Iyz_kgm2: -1.106
  cg_height_m: 0.98277
  initial_roll_deg: 0.0
  initial_pitch_deg: 0.0         # lost in the OCR; level start
  initial_yaw_deg: 0.0

suspension:                      # A.1.4, A.1.6
  front:
    description: live beam axle, dual rate coil springs NRC9448, Panhard rod, dampers RNB104320
    spring_rate_N_per_m: 39431
    spring_free_length_mm: 388.62
    spring_coils: 8
    spring_load_capacity_lb: 585.00
    unsprung_cg_height_mm: 371.67
    roll_centre_height_mm: 394.42
    # Figure A.3 is lost except for its end points (about +4 kN at +1 m/s and -7 kN at
    # -1 m/s). Choice: this piecewise-linear curve through them, progressive towards zero
    # speed; velocity positive in compression. Front and rear use the same curve.
    damper:
      velocity_mps: [-1.0, -0.5, -0.2, -0.05, 0.0, 0.05, 0.2, 0.5, 1.0]
      force_N:      [-7000, -4300, -2200, -700, 0, 350, 1200, 2400, 4000]
  rear:
    description: 3050 kg live beam axle, multi-rate coil springs NRC6389, A frame, dampers ANR3538
    spring_rate_N_per_m: 57816
    spring_free_length_mm: 407.00
    spring_coils: 8
    spring_load_capacity_lb: 643.97
    unsprung_cg_height_mm: 375.88
    roll_centre_height_mm: 372.53
    damper:
      velocity_mps: [-1.0, -0.5, -0.2, -0.05, 0.0, 0.05, 0.2, 0.5, 1.0]
      force_N:      [-7000, -4300, -2200, -700, 0, 350, 1200, 2400, 4000]

tyre:                            # A.1.7, 205R16 on standard steel wheels
  designation: 205R16
  free_radius_cm: 38
  dynamic_radius_cm: 37.9
  width_cm: 25.8
  contact_width_cm: 24.8
  wheel_inertia_kgm2: 1.0
  profile_factor: 0.85
  profile_depth_cm: 1.0
  grip_coefficient: 0.9
  max_pressure_bar: 4.0
  # Load-deflection law (choice, the thesis lists the parameters but not the law; see the
  # TyreConfig docstring): c_z = 1000 (a1 + b1 (p/p_max)^b3) N/m, rim bottoming at a2 mm
  # with extra stiffness b2 kN/m. 220.7 kN/m at 1.9 bar, 249.2 kN/m at 3.3 bar.
  a1: 10
  a2: 40
  b1: 250
  b2: 3000
  b3: 0.23
  vertical_damping_Ns_per_m: 50   # A.1.7; declared, not applied (see the schema: the soil damping of eq. 4.20 acts instead)
  nominal_load_N: 6000
  lambda_1: 1.0
  lambda_2: 1.0
  inflation_pressure_front_bar: 1.9
  inflation_pressure_rear_bar: 3.3

steering:                        # ch. 4.2.7 (eq. 4.66-4.77)
  steering_ratio: null           # not given in the thesis; steer inputs are road-wheel angles
  ackermann_proportion: 1.0      # choice: full Ackermann
  # Choice: the inner road-wheel angle at full lock of an Ackermann geometry whose outer
  # wheel turns on the 6.4 m minimum radius: asin(2.794/6.4) = 25.9 deg outer, 33.2 deg inner.
  max_road_wheel_angle_deg: 33.0

aero:                            # eq. 4.55; the thesis gives no values (choice)
  drag_coefficient: 0.55         # box-shaped off-road body
  frontal_area_m2: 3.0           # about 0.85 x width x height
  air_density_kg_per_m3: 1.225   # ISA sea level

brakes:                          # choice (not in the thesis): disc brakes, 60:40 front:rear
  max_torque_front_axle_Nm: 4500
  max_torque_rear_axle_Nm: 3000

engine:                          # A.1.8, TDS5 2.5 l inter-cooled direct-injection diesel
  model: TDS5 2.5 l diesel, 5 cylinders, 19.5:1, bore 84.5 mm, stroke 89.0 mm
  displacement_l: 2.495
  cylinders: 5
  # Figure A.4 is lost. Choice: a full-load curve through the two published points,
  # 300 N m @ 1950 rpm (maximum torque) and 229.6 N m @ 4200 rpm (101 kW, maximum power),
  # rising from idle and falling to the governor, which cuts the fuel to zero over 2 % above
  # the governed speed.
  torque_curve:
    speed_rpm: [750, 1000, 1250, 1500, 1750, 1950, 2250, 2500, 3000, 3500, 4200, 4600]
    torque_Nm: [165, 205, 240, 270, 292, 300, 297, 292, 280, 262, 229.6, 150]
  idle_speed_rpm: 750
  governed_speed_rpm: 4600       # choice
  inertia_kgm2: 0.1              # engine and flywheel, A.1.9
  friction_torque_Nm: 12.0       # choice: motoring drag at closed throttle
  friction_viscous_Nms_per_rad: 0.03  # choice (about 27 N m total at 4600 rpm)

clutch:                          # eq. 4.79-4.83; no values in the thesis (choice)
  friction_surfaces: 2
  outer_radius_m: 0.1175         # 235 mm single dry plate
  inner_radius_m: 0.075
  kinetic_friction: 0.30
  static_friction: 0.40
  clamp_force_N: 8000            # static capacity about 626 N m, 2.1 x the maximum torque
  damping_engine_side_Nms_per_rad: 0.01
  damping_transmission_side_Nms_per_rad: 0.01
  transmission_inertia_kgm2: 0.01

gearbox:                         # A.1.9, R380 manual 5-speed
  model: R380
  ratios: [3.321, 2.132, 1.397, 1.000, 0.770]
  efficiencies: [0.95, 0.95, 0.96, 0.98, 0.96]   # choice (direct drive best)
  inertia_kgm2: 0.0897
  shift_time_s: 0.5              # choice

transfer_case:                   # A.1.9, LT230
  model: LT230
  high_ratio: 1.411
  low_ratio: 3.320
  range: high
  efficiency: 0.97               # choice

axle_differentials:              # A.1.9, FTC2750
  model: FTC2750
  front_ratio: 3.54
  rear_ratio: 3.54
  efficiency: 0.97               # choice

inertias:                        # A.1.9, kg m^2 (engine, gearbox and wheel in their sections)
  gb_to_centre_kgm2: 0.001
  centre_differential_kgm2: 0.1957
  front_prop_kgm2: 0.002320
  rear_prop_kgm2: 0.001304
  front_differential_kgm2: 0.0845
  rear_differential_kgm2: 0.0845
  axle_FL_kgm2: 0.001
  axle_FR_kgm2: 0.001
  axle_RL_kgm2: 0.001
  axle_RR_kgm2: 0.001

shafts:                          # A.1.9: stiffness [N m/rad], damping [N m s/rad]
  gb_to_centre: {stiffness_Nm_per_rad: 1200, damping_Nms_per_rad: 1, initial_offset_rad: 0, backlash_rad: 0}
  front_prop:   {stiffness_Nm_per_rad: 1000, damping_Nms_per_rad: 10, initial_offset_rad: 0, backlash_rad: 0}
  rear_prop:    {stiffness_Nm_per_rad: 1000, damping_Nms_per_rad: 10, initial_offset_rad: 0, backlash_rad: 0}
  axle_FL:      {stiffness_Nm_per_rad: 7200, damping_Nms_per_rad: 50, initial_offset_rad: 0, backlash_rad: 0}
  axle_FR:      {stiffness_Nm_per_rad: 7200, damping_Nms_per_rad: 50, initial_offset_rad: 0, backlash_rad: 0}
  axle_RL:      {stiffness_Nm_per_rad: 7200, damping_Nms_per_rad: 50, initial_offset_rad: 0, backlash_rad: 0}
  axle_RR:      {stiffness_Nm_per_rad: 7200, damping_Nms_per_rad: 50, initial_offset_rad: 0, backlash_rad: 0}

default_devices:                 # used by layouts that name a visco unit without a device
  vc: {device: vc, fluid: vc}          # section 6.3: viscous coupling
  lsd_ss: {device: lsd1, fluid: lsd1}  # section 6.3: visco-lock LSD I
  lsd_sc: {device: lsd1, fluid: lsd1}
