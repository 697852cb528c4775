kind: device
# Visco-lock limited-slip differential LSD I of section 6.3 (thesis appendix A.2 parts 1, 2, 3 and 5). SI units as in the table.
name: lsd1
description: Visco-lock limited-slip differential LSD I of section 6.3
notes:
  - "steel specific heat read 434 J/(kg K) (printed 4340)"
  - "filling ratio printed under [%] read as a fraction"
device_type: lsd
default_fluid: lsd1
inner_plate:                     # part 1
  thickness_m: 0.0005588
  outer_radius_m: 0.058530
  slot_inner_radius_m: 0.045470
  slot_width_m: 0.002790
  tab_angle_deg: 15.0            # 2 gamma
  edge_height_m: 0.000033
  n_tabs: 24
  mass_kg: 0.02758
  coulomb_friction: 0.1
  count: 10
outer_plate:                     # part 2
  thickness_m: 0.0005588
  inner_radius_m: 0.035584
  hole_diameter_m: 0.0074
  n_holes: 18
  mass_kg: 0.02669
  count: 11
spacer:                          # part 3
  thickness_m: 0.0009398
  mass_kg: 0.00235
  count: 9
fluid_mass_kg: 0.0278              # part 4: total mass of silicone fluid
housing:                         # part 5
  length_m: 0.036605
  outer_diameter_m: 0.1397
  inner_diameter_m: 0.1245
  end_wall_thickness_m: 0.011
  effective_area_factor: 0.73
  hub_outer_diameter_m: 0.068
  hub_inner_diameter_m: 0.0410
  filling_ratio: 0.86              # printed under [%] as 0.86: a fraction
  mass_kg: 2.9069
  conduction_coefficient_W_per_m2K: 400.0
  convection_coefficient_W_per_m2K: 10.0
  pressure_rating_Pa: 1.0e+7        # 100 bar: assumed, not in A.2 (guard rail)
steel:
  density_kg_per_m3: 7832
  shear_modulus_Pa: 1.0e+11
  thermal_conductivity_W_per_mK: 63.9
  specific_heat_J_per_kgK: 434   # printed 4340; read 434 (carbon steel)
  linear_expansion_per_K: 16.2e-06
  line_contact_to_volume: 3
