# Steady drainage from the porous zone of urea (dissertation §5.6, Fig 5.16): the transient case
# (urea_drainage_transient.yaml: same channel ending at the seepage face, zones, material,
# boundaries and time step) with the clear water held at 0.35 m (porous.held_level: after every
# step the clear-water zone is reset to 0.35 m; monitor held_volume is the water added) until
# steady. The exact discharge of the steady state is Dupuit-Charny's
# q = K (h1^2 - h2^2) / (2 L) = 2.145e-4 m^2/s (h1 = 0.35 m, h2 = 0, L = 2.43 m) for the Darcy
# flux n u of this model: the rate of held_volume, or of -boundary_inflow, once steady. The
# phreatic surface is written at the profile times (profiles/phreatic_t*.csv) to compare with
# the Dupuit parabola (scripts/plot_drainage.py draws them). The verification test
# (tests/integration/porous_validation.cpp, "dupuit") runs the same set-up on 2 cm cells.
name: urea_drainage_steady
description: "Urea drainage, reservoir held at 0.35 m (Pophet §5.6), 324 x 50 cells"
grid:
  origin: [-3.24, 0.0]
  extent: [3.24, 0.5]
  cells: [324, 50]
time:
  end: 3600
  cfl: 0.5
  gravity_wave_cfl: 1.25
  max_dt: 0.1
materials:
  water: {density: 1000, viscosity: 1.0e-3}
  air: {density: 1.0, viscosity: 1.48e-5}
physics:
  heavy_material: water
initial:
  regions:
    - {type: box, material: water, min: [-3.24, 0.0], max: [0.0, 0.35]}
porous:
  regions:
    - {type: box, min: [-2.43, 0.0], max: [0.0, 0.5], porosity: 0.422,
       hydraulic_conductivity: 8.51e-3}
  held_level: {type: box, min: [-3.24, 0.0], max: [-2.43, 0.5], level: 0.35}
boundaries:
  x_min: no_slip
  x_max: open
  z_min: no_slip
  z_max: open
output:
  fields: [gamma, velocity, pressure, porous_mask]
  field_interval: 300
  monitors: [volume, held_volume, boundary_inflow, residual_height, linear_iterations]
  monitor_interval: 10
  profile_times: [600, 1200, 1800, 2400, 3000, 3600]
  checkpoint_interval: 600
solver:
  type: two_phase
  # Tens of thousands of steps: the default 1e-10 lets the water balance drift to 5e-10 of the
  # volume over 40 min (the residual divergence of each solve); 1e-12 keeps it under 1e-10.
  pressure_tolerance: 1.0e-12
