kind: fluid
# Tuning fluid B (appendix A.2, section 6.3.3)
name: B
description: Tuning fluid B (appendix A.2, section 6.3.3)
nominal_viscosity_m2_per_s: 0.10     # 100,000 cSt at 25 C
critical_shear_rate_per_s: 100
slope_m: -0.4716
density_kg_per_m3: 976.0
reference_temperature_C: 25.0
temperature_constant_A: 1.4
temperature_law: log_log
thermal_expansion_per_K: 0.00099
bulk_modulus_Pa: 6.25e+8
thermal_conductivity_W_per_mK: 0.174
specific_heat_J_per_kgK: 1444
max_service_temp_C: 250.0        # guard rail: short-term limit of a silicone fluid sealed from air (not in A.2)
