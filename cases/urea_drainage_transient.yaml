# Transient drainage from a porous zone of urea (dissertation §5.3-5.4, Table 5.1, Figs 5.4-5.11),
# the production set-up: the channel of the dissertation's Fig 5.4 ending at the seepage face.
# From upstream: the clear water zone -3.24 <= x <= -2.43 (0.81 m) and the porous zone of urea
# -2.43 <= x <= 0 (2.43 m, the suGWFoam domain of §5.5; n = 0.422, K = 8.51 mm/s), both filled to
# 0.4 m; 1 cm cells, 0.5 m high. The gate at the end of the porous zone (x = 0) is removed at t = 0:
# the run starts without it. Boundaries (§5.4.1): no-slip walls, outlet (open) at the top and at
# the right end, which here is the seepage face itself.
#
# Why the empty zone 0 <= x <= 1.43 of Fig 5.4 is left out: what leaves the seepage face falls
# freely and runs off along the empty zone's bed at ~3 m/s to the outlet, supercritical, so it
# cannot act back on the porous zone; the face sees the atmosphere in both set-ups. That run-off
# is what limits the time step of the full channel (urea_drainage_transient_full.yaml) to ~1.4 ms
# at 1 cm: 40 min would be ~1.7e6 steps, hours. Without it Δt is set by the nearly still
# reservoir surface alone, so time.gravity_wave_cfl is raised to 1.25 (Δt = 40 ms; see
# docs/case-format.md, time). The test validation_porous_truncation runs both set-ups to 10 s and
# compares the reservoir level, the volume drained through x = 0 and the phreatic surface.
# The dissertation puts a slip wall under the porous zone; one bed condition per side is what the
# solver has, and there the Darcy drag exceeds the wall shear of the first cell by
# n h^2 / (2 k) ~ 2e4, so no-slip and slip give the same flow in the medium.
# Outputs: the clear-water level at the upstream wall (monitor residual_height, as Fig 5.11), the
# volume drained (boundary_inflow, negative), and the phreatic surface at 0.4, 1, 5, 10, 20 and
# 40 min (profiles/phreatic_t*.csv, Figs 5.5-5.9); scripts/plot_drainage.py draws them.
name: urea_drainage_transient
description: "Urea drainage (Pophet §5.4), to the seepage face, 324 x 50 cells, to 40 min"
grid:
  origin: [-3.24, 0.0]
  extent: [3.24, 0.5]
  cells: [324, 50]
time:
  end: 2400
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
    - {type: box, material: water, min: [-3.24, 0.0], max: [0.0, 0.4]}
porous:
  regions:
    - {type: box, min: [-2.43, 0.0], max: [0.0, 0.5], porosity: 0.422,
       hydraulic_conductivity: 8.51e-3}
boundaries:
  x_min: no_slip
  x_max: open
  z_min: no_slip
  z_max: open
output:
  fields: [gamma, velocity, pressure, porous_mask]
  field_interval: 60
  monitors: [volume, residual_height, boundary_inflow, kinetic_energy, linear_iterations]
  monitor_interval: 1
  profile_times: [24, 60, 300, 600, 1200, 2400]
  checkpoint_interval: 300
solver:
  type: two_phase
  # Tens of thousands of steps: the default 1e-10 lets the water balance drift to 5e-10 of the
  # volume over 40 min (the residual divergence of each solve); 1e-12 keeps it under 1e-10.
  pressure_tolerance: 1.0e-12
