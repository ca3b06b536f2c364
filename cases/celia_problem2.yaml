# Celia, Bouloutas & Zarba (1990), Water Resour. Res. 26(7), infiltration problem 2 in SI units:
# a 0.6 m column of sand (van Genuchten, n = 2) at h = -10 m wetted from the top at h = -0.75 m,
# bottom held at -10 m. Reference profiles at 17, 50 and 95 ks in
# ../shared/reference/richards/celia1990_p2_si_*.csv (depth from the top). z = 0 is the bottom.
name: celia_problem2
description: "Celia et al. (1990) problem 2 (SI), 0.6 m column, 5 mm cells, mixed form"
grid:
  extent: [0.005, 0.6]
  cells: [1, 120]
time:
  end: 95000
  max_dt: 2000
  initial_dt: 1.0
solver:
  type: richards
richards:
  soils:
    sand:
      model: van_genuchten
      theta_r: 0.102
      theta_s: 0.368
      alpha: 3.35                       # 1/m
      n: 2.0
      saturated_conductivity: 9.22e-5   # m/s (k = 9.4e-12 m^2, water at 1e-3 Pa s)
      specific_storage: 0.0
  initial: {head: -10.0}
  boundaries:
    z_max: {type: head, value: -0.75}
    z_min: {type: head, value: -10.0}
  profiles:
    - {name: column, x: 0.0025}
  phreatic_surface: false
  numerics:
    form: mixed
    iteration: newton
output:
  fields: [h, theta, saturation, conductivity, darcy_flux]
  field_interval: 19000
  profile_times: [17000, 50000, 95000]
  monitors: [mass_balance, water_volume, net_inflow, nonlinear_iterations, linear_iterations,
             substeps, rejected_steps]
