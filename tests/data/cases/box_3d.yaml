# Small 3-D case: a block carried by a uniform diagonal velocity through a periodic box.
name: box_3d
grid:
  dimension: 3
  extent: [1.0, 0.5, 0.5]
  cells: [16, 8, 10]
time:
  end: 0.2
  cfl: 0.4
materials:
  water: {density: 1000, viscosity: 1.0e-3}
  air: {density: 1.2, viscosity: 1.8e-5}
initial:
  regions:
    - {type: box, material: water, min: [0.2, 0.1, 0.1], max: [0.5, 0.3, 0.3]}
boundaries:
  x_min: periodic
  x_max: periodic
  y_min: periodic
  y_max: periodic
  z_min: periodic
  z_max: periodic
output:
  fields: [gamma, velocity]
  field_interval: 0.1
  monitors: [volume, gamma_min, gamma_max]
solver:
  type: advection
  advection_scheme: plic
  velocity: {type: uniform, velocity: [1.0, 0.5, 0.25]}
