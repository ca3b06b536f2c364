# Dry granular dam break of Evangelista et al. (dissertation §4.9, Tables 4.1-4.2): sand A
# (d = 0.2 mm, grain density 2680 kg/m3, solid fraction 0.47, bulk density 1259.6 kg/m3),
# constant friction mu = 0.65 (atan 0.65 = 33.024 deg), column H0 = 0.2 m, L = 0.5 m against the
# upstream wall, sudden release (no gate), 5 mm cells, no-slip bed, to t = 1.5 s.
# Viscosity floor rho sqrt(g) d^1.5 (the grain-scale floor of Lagree et al. 2011).
name: evangelista_sand_a_h02
grid:
  extent: [1.5, 0.25]
  cells: [300, 50]
time:
  end: 1.5
  cfl: 0.5
  max_dt: 0.002
materials:
  sand: {model: constant_friction, density: 1259.6, friction_angle_deg: 33.024,
         viscosity_min: 0.01116}
  air: {density: 1.2, viscosity: 1.8e-5}
initial:
  regions:
    - {type: box, material: sand, min: [0.0, 0.0], max: [0.5, 0.2]}
boundaries:
  x_min: no_slip
  x_max: no_slip
  z_min: no_slip
  z_max: open
output:
  fields: [gamma, velocity, pressure, viscosity, strain_rate, yield_function]
  field_interval: 0.1
  monitors: [volume, kinetic_energy, front, linear_iterations, pressure_clipped_cells]
  profile_times: [0.1, 0.2, 0.3, 0.4, 0.6, 1.0, 1.5]
solver:
  type: two_phase
