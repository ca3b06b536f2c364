# Small single-vortex case for the parallel, restart and signal tests (fast: ~200 steps).
name: vortex_small
grid:
  extent: [1.0, 1.0]
  cells: [40, 32]
time:
  end: 1.0
  cfl: 0.5
  max_dt: 0.1
materials:
  water: {density: 1000, viscosity: 1.0e-3}
  air: {density: 1.2, viscosity: 1.8e-5}
initial:
  regions:
    - {type: disk, material: water, centre: [0.5, 0.75], radius: 0.15}
output:
  fields: [gamma, velocity, density, viscosity]
  field_interval: 0.25
  monitors: [volume, gamma_min, gamma_max, kinetic_energy, front, residual_height]
  profile_times: [0.5]
  checkpoint_interval: 0.5
solver:
  type: advection
  advection_scheme: plic
  velocity: {type: single_vortex, period: 2.0}
