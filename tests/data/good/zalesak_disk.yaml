# Zalesak-style disk in solid-body rotation (kinematic advection test).
name: zalesak_disk
description: "Slotted disk, one full revolution"
grid:
  dimension: 2
  origin: [0.0, 0.0]
  extent: [1.0, 1.0]
  cells: [100, 100]
time:
  end: 1.0
  cfl: 0.4
  max_dt: 0.01
  initial_dt: 1e-4
physics:
  gravity: [0, -9.81]
materials:
  water: {model: newtonian, density: 1000, viscosity: 1.0e-3}
  air: {density: 1.0, viscosity: 1.8e-5}
initial:
  regions:
    - {type: disk, material: water, centre: [0.5, 0.75], radius: 0.15}
    - {type: box, material: air, min: [0.475, 0.6], max: [0.525, 0.85]}
boundaries:
  x_min: no_slip
  x_max: free_slip
  z_min: no_slip
  z_max: open
output:
  fields: [gamma, velocity]
  field_interval: 0.05
  monitors: [volume, gamma_min, gamma_max]
  monitor_interval: 0
  profile_times: [0.25, 0.5, 0.75]
  checkpoint_interval: 0.5
  checkpoint_keep: 2
solver:
  type: advection
  advection_scheme: plic
  velocity:
    type: rotation
    centre: [0.5, 0.5]
    angular_velocity: 6.283185307179586
solver_options:
  vof: "-ksp_type cg -pc_type jacobi"
