# Celia, Bouloutas & Zarba (1990), Water Resour. Res. 26(7), problem 1: infiltration into a
# 0.4 m column of sand with the Haverkamp et al. (1977) functions (parameters for h in cm, so
# head_scale = 0.01 m), initially at h = -61.5 cm, top held at -20.7 cm, bottom at -61.5 cm, to
# 360 s. The wetting front (θ midway between initial and top values) is near 14.87 cm depth.
# z = 0 is the bottom of the column.
name: celia_problem1
description: "Celia et al. (1990) problem 1 (Haverkamp sand), 0.4 m column, 2.5 mm cells"
grid:
  extent: [0.0025, 0.4]
  cells: [1, 160]
time:
  end: 360
  max_dt: 10
  initial_dt: 0.1
solver:
  type: richards
richards:
  soils:
    sand:
      model: haverkamp
      theta_r: 0.075
      theta_s: 0.287
      alpha: 1.611e6
      beta: 3.96
      A: 1.175e6
      gamma: 4.74
      head_scale: 0.01                  # the parameters are for h in cm
      saturated_conductivity: 9.44e-5   # m/s (0.00944 cm/s)
  initial: {head: -0.615}
  boundaries:
    z_max: {type: head, value: -0.207}
    z_min: {type: head, value: -0.615}
  profiles:
    - {name: column, x: 0.00125}
  phreatic_surface: false
  numerics:
    form: mixed
    iteration: newton
output:
  fields: [h, theta, conductivity, darcy_flux]
  profile_times: [360]
  monitors: [mass_balance, mass_balance_step, water_volume, net_inflow, nonlinear_iterations,
             linear_iterations, substeps, rejected_steps]
