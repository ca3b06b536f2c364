# 3-D dam break column on a periodic strip; exercises 3-D arrays and y sides.
name: dam_break_3d
grid:
  dimension: 3
  origin: [-0.5, 0, 0]
  extent: [1.0, 0.2, 0.5]
  cells: [40, 8, 20]
time:
  end: 2.0
physics:
  slope_deg: 30
materials:
  water: {density: 1000, viscosity: 1e-3}
  air: {density: 1.2}
initial:
  regions:
    - type: box
      material: water
      min: [-0.5, 0, 0]
      max: [-0.3, 0.2, 0.4]
    - type: disk
      material: water
      centre: [0.2, 0.1, 0.1]
      radius: 0.05
    - type: height
      material: water
      profile: [[-0.5, 0.05], [0.5, 0.1]]
boundaries:
  y_min: periodic
  y_max: periodic
  z_max: open
output:
  monitors: [volume, kinetic_energy, front]
solver:
  velocity: {type: uniform, velocity: [1.0, 0.0, 0.0]}
