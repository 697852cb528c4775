kind: fluid
# Silicone fluid of the viscous coupling (appendix A.2 part 4, VC; sections 5.6.2, 6.3)
name: vc
description: Silicone fluid of the viscous coupling (appendix A.2 part 4, VC; sections 5.6.2, 6.3)
notes:
  - "slope m read -0.3586 (printed 0.3586)"
nominal_viscosity_m2_per_s: 0.03     # 30,000 cSt at 25 C
critical_shear_rate_per_s: 100
slope_m: -0.3586          # printed 0.3586; read negative (pseudo-plastic fluid)
density_kg_per_m3: 976.0
reference_temperature_C: 25.0
temperature_constant_A: 1.84
temperature_law: log_log
thermal_expansion_per_K: 0.00096
bulk_modulus_Pa: 6.25e+8
thermal_conductivity_W_per_mK: 0.145
specific_heat_J_per_kgK: 1444
max_service_temp_C: 250.0        # guard rail: short-term limit of a silicone fluid sealed from air (not in A.2)
