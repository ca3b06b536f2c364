# Dry granular collapse of Mangeney et al. (dissertation §4.10, Tables 4.1-4.2): glass beads
# (d = 0.7 mm, grain density 2500 kg/m3, solid fraction 0.62, bulk density 1550 kg/m3), column
# H0 = 0.14 m, L = 0.2 m behind a gate at x = 0 lifted at 2.3 m/s (uniform), channel slope
# 0 deg (gravity rotated), 2.5 mm cells, no-slip bed, to t = 1.2 s. Viscosity floor
# rho sqrt(g) d^1.5 = 0.0899 Pa s (the grain-scale floor of Lagree et al. 2011).
# Rheology: mu(I) with (mu_s, mu_2, I0) = (0.48, 0.73, 0.4).
# One run of the sensitivity sweeps of §4.10.1 (Fig 4.13); compare with mangeney_slope0_mui:
# scripts/plot_run.py runs/mangeney_slope0_mui runs/mangeney_slope0_mui_i004 --xlim=-0.2,0.4
name: mangeney_slope0_mui_i004
grid:
  origin: [-0.2, 0.0]
  extent: [1.2, 0.16]
  cells: [480, 64]
time:
  end: 1.2
  cfl: 0.5
  max_dt: 0.002
physics:
  slope_deg: 0.0
materials:
  beads: {model: mu_of_i, density: 1550.0, mu_s: 0.48, mu_2: 0.73, I0: 0.4,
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
  profile_times: [0.06, 0.1, 0.2, 0.3, 0.4, 0.6, 0.8, 1.2]
solver:
  type: two_phase
