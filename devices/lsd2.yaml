kind: device
# Visco-lock limited-slip differential LSD II of section 5.6.1 (test rig) (thesis appendix A.2 parts 1, 2, 3 and 5). SI units as in the table.
name: lsd2
description: Visco-lock limited-slip differential LSD II of section 5.6.1 (test rig)
notes:
  - "steel specific heat read 434 J/(kg K) (printed 4340)"
  - "filling ratio printed under [%] read as a fraction"
  - "housing.inner_diameter_m: A.2 prints 54.5 mm, below the inner plate diameter 79.6 mm (2 x 39.8 mm); kept as printed (it sets the core-to-housing conductance), the plate radii are confirmed by the fluid volume"
  - "housing.length_m: A.2 prints 33 mm with 11 mm end walls, 11 mm inside, below the plate stack 14.7 mm (14 x 0.4 mm + 13 x 0.7 mm); kept as printed"
  - "spacer.count: A.2 prints 13 spacers for 13 inner plates, where the VC and LSD I have one fewer than inner plates; kept as printed (13 x 0.0005 kg, 2.8 J/K of the 138.7 J/K core)"
device_type: lsd
default_fluid: lsd2
inner_plate:                     # part 1
  thickness_m: 0.00040
  outer_radius_m: 0.03980
  slot_inner_radius_m: 0.02750
  slot_width_m: 0.00216
  tab_angle_deg: 15.0            # 2 gamma
  edge_height_m: 0.000033
  n_tabs: 24
  mass_kg: 0.0085
  coulomb_friction: 0.1
  count: 13
outer_plate:                     # part 2
  thickness_m: 0.00040
  inner_radius_m: 0.02725
  hole_diameter_m: 0.0074
  n_holes: 18
  mass_kg: 0.0106
  count: 14
spacer:                          # part 3
  thickness_m: 0.0007
  mass_kg: 0.0005
  count: 13
fluid_mass_kg: 0.0163              # part 4: total mass of silicone fluid
housing:                         # part 5
  length_m: 0.033
  outer_diameter_m: 0.10224
  inner_diameter_m: 0.05450
  end_wall_thickness_m: 0.011
  effective_area_factor: 0.85
  hub_outer_diameter_m: 0.0325
  hub_inner_diameter_m: 0.0112
  filling_ratio: 0.85              # printed under [%] as 0.85: a fraction
  mass_kg: 2.0532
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
