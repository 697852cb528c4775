kind: fluid
# Silicone fluid of the visco-lock LSD I (appendix A.2 part 4; section 6.3)
name: lsd1
description: Silicone fluid of the visco-lock LSD I (appendix A.2 part 4; section 6.3)
nominal_viscosity_m2_per_s: 0.1     # 100,000 cSt at 25 C
critical_shear_rate_per_s: 100
slope_m: -0.4716
density_kg_per_m3: 976.0
reference_temperature_C: 25.0
temperature_constant_A: 1.40
temperature_law: log_log
thermal_expansion_per_K: 0.00096   # printed 96E-05
bulk_modulus_Pa: 6.25e+8
thermal_conductivity_W_per_mK: 0.174
specific_heat_J_per_kgK: 1444
max_service_temp_C: 250.0        # guard rail: short-term limit of a silicone fluid sealed from air (not in A.2)
