# Default case (until the granular solvers land): Zalesak's slotted disk carried once round by a
# solid-body rotation, with geometric (PLIC) VOF advection. After one revolution the disk should
# be back where it started, with its volume conserved to round-off and 0 <= gamma <= 1.
name: zalesak_disk
description: "Slotted disk (r = 0.15, slot 0.05 x 0.25) in solid rotation, one revolution"
grid:
  dimension: 2
  extent: [1.0, 1.0]
  cells: [128, 128]
time:
  end: 1.0
  cfl: 0.5
  max_dt: 0.01
materials:
  water: {density: 1000, viscosity: 1.0e-3}
  air: {density: 1.2, viscosity: 1.8e-5}
initial:
  regions:
    - {type: disk, material: water, centre: [0.5, 0.75], radius: 0.15}
    - {type: box, material: air, min: [0.475, 0.6], max: [0.525, 0.85]}
output:
  fields: [gamma, velocity, density]
  field_interval: 0.05
  monitors: [volume, gamma_min, gamma_max]
  profile_times: [0.5]
  checkpoint_interval: 0.25
solver:
  type: advection
  advection_scheme: plic
  velocity:
    type: rotation
    centre: [0.5, 0.5]
    angular_velocity: 6.283185307179586
