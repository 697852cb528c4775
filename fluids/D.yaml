kind: fluid
# Tuning fluid D (appendix A.2, section 6.3.3)
name: D
description: Tuning fluid D (appendix A.2, section 6.3.3)
notes:
  - "no log-log constant (printed \"Table\"): eq. 5.1 in kcSt cannot describe a 1 kcSt fluid, so the Dow Corning law (eq. 5.2) is used; A = 4.46 extrapolated from fluids B and C is kept as data"
nominal_viscosity_m2_per_s: 0.001     # 1,000 cSt at 25 C
critical_shear_rate_per_s: 10000
slope_m: -0.39
density_kg_per_m3: 976.0
reference_temperature_C: 25.0
# Printed "Table". Power-law extrapolation A = 2.5 (nu/0.01)^-0.2518 through fluids B and C
# (it gives 1.90 for the VC fluid, printed 1.84). Kept as data only: the log-log law (eq. 5.1,
# viscosity in kcSt) cannot describe a 1 kcSt fluid, so this fluid uses the Dow Corning law.
temperature_constant_A: 4.46
temperature_law: dow_corning
thermal_expansion_per_K: 0.00099
bulk_modulus_Pa: 6.25e+8
thermal_conductivity_W_per_mK: 0.174
specific_heat_J_per_kgK: 1444
max_service_temp_C: 250.0        # guard rail: short-term limit of a silicone fluid sealed from air (not in A.2)
