# Dry granular dam break of Evangelista et al. (dissertation §4.9, Tables 4.1-4.2): sand B
# (d = 1.6 mm, grain density 2560 kg/m3, solid fraction 0.57, bulk density 1459.2 kg/m3),
# constant friction mu = 0.65 (atan 0.65 = 33.024 deg), column H0 = 0.3 m, L = 0.6 m against the
# upstream wall, sudden release (no gate), 5 mm cells, no-slip bed, to t = 1.5 s.
# Viscosity floor rho sqrt(g) d^1.5 (the grain-scale floor of Lagree et al. 2011).
name: evangelista_sand_b_h03
grid:
  extent: [1.6, 0.35]
  cells: [320, 70]
time:
  end: 1.5
  cfl: 0.5
  max_dt: 0.002
materials:
  sand: {model: constant_friction, density: 1459.2, friction_angle_deg: 33.024,
         viscosity_min: 0.2925}
  air: {density: 1.2, viscosity: 1.8e-5}
initial:
  regions:
    - {type: box, material: sand, min: [0.0, 0.0], max: [0.6, 0.3]}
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
