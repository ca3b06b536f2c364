# Martin & Moyce (1952) water-column collapse, n^2 = 2: a column a = 0.2 m wide and 0.4 m tall
# released at t = 0 in a 1.6 x 0.5 m tank with an open top, 5 mm cells (as the OpenFOAM interFoam
# anchor in ../shared/anchors/openfoam_water_column). Reference data: ../shared/reference/dambreak/.
name: water_dam_break
description: "Martin & Moyce n^2 = 2 water column, a = 0.2 m, 320 x 100 cells"
grid:
  extent: [1.6, 0.5]
  cells: [320, 100]
time:
  end: 0.4
  cfl: 0.5
  max_dt: 0.005
materials:
  water: {density: 1000, viscosity: 1.0e-3}
  air: {density: 1.0, viscosity: 1.48e-5}
initial:
  regions:
    - {type: box, material: water, min: [0.0, 0.0], max: [0.2, 0.4]}
boundaries:
  x_min: no_slip
  x_max: no_slip
  z_min: no_slip
  z_max: open
output:
  fields: [gamma, velocity, pressure]
  field_interval: 0.02
  monitors: [volume, kinetic_energy, front, residual_height, linear_iterations, gamma_min, gamma_max,
             light_volume]
  checkpoint_interval: 0.2
solver:
  type: two_phase
