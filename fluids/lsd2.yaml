kind: fluid
# Silicone fluid of the visco-lock LSD II (appendix A.2 part 4; section 5.6.1)
name: lsd2
description: Silicone fluid of the visco-lock LSD II (appendix A.2 part 4; section 5.6.1)
notes:
  - "temperature constant A = 1.37 (text -1.37, table 1.37)"
nominal_viscosity_m2_per_s: 0.08     # 80,000 cSt at 25 C
critical_shear_rate_per_s: 80
slope_m: -0.85
density_kg_per_m3: 976.0
reference_temperature_C: 25.0
temperature_constant_A: 1.37      # printed -1.37 in the text and 1.37 in the table; 1.37 used
temperature_law: log_log
thermal_expansion_per_K: 0.00096
bulk_modulus_Pa: 6.25e+8
thermal_conductivity_W_per_mK: 0.145
specific_heat_J_per_kgK: 1444
max_service_temp_C: 250.0        # guard rail: short-term limit of a silicone fluid sealed from air (not in A.2)
