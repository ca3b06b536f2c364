# Steady drainage through the urea block (dissertation §5.6, Fig 5.16): the setup of
# urea_drainage_richards.yaml with the clear-water level held at 0.35 m. The block starts at rest
# at the reservoir level and drains through the downstream seepage face to the steady state
# (about 2 h of simulated time; the outflow monitor levels off).
name: urea_steady_richards
description: "Urea steady drainage, upstream level 0.35 m (§5.6), 243 x 40 cells"
grid:
  origin: [-2.43, 0.0]
  extent: [2.43, 0.4]
  cells: [243, 40]
time:
  end: 7200
  max_dt: 120
  initial_dt: 0.01
solver:
  type: richards
richards:
  soils:
    urea:
      model: van_genuchten
      theta_r: 0.01
      theta_s: 0.42
      alpha: 30.0                      # 1/m
      n: 10.0
      saturated_conductivity: 0.00851  # m/s
      specific_storage: 0.0
  initial: {total_head: 0.35}          # at rest at the reservoir level
  boundaries:
    x_min: {type: seepage, level: 0.35}
    x_max: seepage
    z_min: no_flow
    z_max: no_flow
  profiles:
    - {name: section_x-1m, x: -1.0}
  numerics:
    form: mixed
    iteration: newton
output:
  fields: [h, total_head, theta, saturation, conductivity, darcy_flux]
  field_interval: 1800
  profile_times: [1800, 3600, 7200]
  monitors: [mass_balance, mass_balance_error, water_volume, net_inflow, seepage_outflow,
             exit_point, nonlinear_iterations, linear_iterations, substeps, rejected_steps]
