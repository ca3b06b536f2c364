# Dry granular collapse of Mangeney et al. in 3-D (dissertation §4.10, Tables 4.1-4.2): glass
# beads, mu(I) (0.48, 0.73, 0.279), column H0 = 0.14 m, L = 0.2 m across the whole 0.1 m channel
# width (Table 4.1), gate at x = 0 lifted at 2.3 m/s, 0 deg, no-slip bed and no-slip side walls
# (y_min/y_max: free_slip gives the 2-D run, as two_phase_checks shows on a channel), 5 mm cells
# (120 x 20 x 32), to t = 1.2 s; about 2 minutes on 1 core. The channel is cut at x = 0.4 m
# (the 2-D front stops at 0.24 m). Plot: scripts/plot_run.py runs/mangeney_slope0_mui_3d
name: mangeney_slope0_mui_3d
grid:
  dimension: 3
  origin: [-0.2, 0.0, 0.0]
  extent: [0.6, 0.1, 0.16]
  cells: [120, 20, 32]
time:
  end: 1.2
  cfl: 0.5
  max_dt: 0.002
physics:
  slope_deg: 0.0
materials:
  beads: {model: mu_of_i, density: 1550.0, mu_s: 0.48, mu_2: 0.73, I0: 0.279,
           grain_diameter: 0.7e-3, grain_density: 2500.0, viscosity_min: 0.0899}
  air: {density: 1.2, viscosity: 1.8e-5}
initial:
  regions:
    - {type: box, material: beads, min: [-0.2, 0.0, 0.0], max: [0.0, 0.1, 0.14]}
boundaries:
  x_min: no_slip
  x_max: open
  y_min: no_slip
  y_max: no_slip
  z_min: no_slip
  z_max: open
gate:
  position: 0.0
  motion: uniform
  speed: 2.3
output:
  fields: [gamma, velocity, pressure, viscosity]
  field_interval: 0.1
  monitors: [volume, kinetic_energy, front, gate_lip, linear_iterations, pressure_clipped_cells]
  profile_times: [0.06, 0.1, 0.2, 0.3, 0.4, 0.6, 0.8, 1.2]
solver:
  type: two_phase
