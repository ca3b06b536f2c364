# Dry granular collapse of Mangeney et al. (dissertation §4.10, Tables 4.1-4.2): glass beads
# (d = 0.7 mm, grain density 2500 kg/m3, solid fraction 0.62, bulk density 1550 kg/m3), column
# H0 = 0.14 m, L = 0.2 m behind a gate at x = 0 lifted at 2.3 m/s (uniform), channel slope
# 22 deg (gravity rotated), 2.5 mm cells, no-slip bed, to t = 2.0 s, when the deposit is at rest
# (the dissertation's figures end at 1.2 s, when it still moves). Viscosity floor
# rho sqrt(g) d^1.5 = 0.0899 Pa s (the grain-scale floor of Lagree et al. 2011).
# Rheology: mu(I) with (mu_s, mu_2, I0) = (0.48, 0.73, 0.279).
# Sensitivity sweeps of §4.10.1: edit mu_s (0.38-0.48), mu_2 (0.68-0.78), I0 (0.279-0.4).
name: mangeney_slope22_mui
grid:
  origin: [-0.2, 0.0]
  extent: [2.08, 0.16]
  cells: [832, 64]
time:
  end: 2.0
  cfl: 0.5
  max_dt: 0.002
physics:
  slope_deg: 22.0
materials:
  beads: {model: mu_of_i, density: 1550.0, mu_s: 0.48, mu_2: 0.73, I0: 0.279,
           grain_diameter: 0.7e-3, grain_density: 2500.0, viscosity_min: 0.0899}
  air: {density: 1.2, viscosity: 1.8e-5}
initial:
  regions:
    - {type: box, material: beads, min: [-0.2, 0.0], max: [0.0, 0.14]}
boundaries:
  x_min: no_slip
  x_max: open
  z_min: no_slip
  z_max: open
gate:
  position: 0.0
  motion: uniform
  speed: 2.3
output:
  fields: [gamma, velocity, pressure, viscosity, strain_rate, inertial_number, yield_function]
  field_interval: 0.1
  monitors: [volume, kinetic_energy, front, gate_lip, linear_iterations, pressure_clipped_cells]
  profile_times: [0.06, 0.1, 0.2, 0.3, 0.4, 0.6, 0.8, 1.2, 2.0]
solver:
  type: two_phase
