# Transient drainage of a saturated urea block (dissertation §5.5, Figs 5.12-5.15): the porous
# zone of the NCCHE dam-break channel, 2.43 m long and 0.4 m high, 1 cm cells, van Genuchten
# parameters of Table 5.2, no flow through the bed and the top. The gate (x = 0) is removed at
# t = 0: the downstream side is a dynamic seepage face with no tail water. The upstream side
# faces the clear-water zone: below the reservoir level h = level - z, above it a seepage face.
# The level series is that of the porous Navier-Stokes run (cases/urea_drainage_transient.yaml,
# see the header of the CSV), as the dissertation drives this model with the reservoir level of
# its Fig. 5.11. Phreatic surfaces at 1, 10, 20, 40 min; saturation along x = -1 m.
name: urea_drainage_richards
description: "Urea transient drainage, Richards (suGWFoam setup of §5.5), 243 x 40 cells"
grid:
  origin: [-2.43, 0.0]
  extent: [2.43, 0.4]
  cells: [243, 40]
time:
  end: 2400
  max_dt: 30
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
  initial: {total_head: 0.4}           # saturated to the top, at rest
  boundaries:
    x_min: {type: seepage, level_file: data/urea_reservoir_level_ns.csv}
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
  field_interval: 600
  profile_times: [60, 600, 1200, 2400]
  monitors: [mass_balance, mass_balance_error, water_volume, net_inflow, seepage_outflow,
             exit_point, nonlinear_iterations, linear_iterations, substeps, rejected_steps]
