# Water under air at rest (1000:1) in a closed-sided tank with an open top: must stay at rest.
name: hydrostatic
grid:
  extent: [0.2, 0.5]
  cells: [20, 50]
time:
  end: 1.0
  cfl: 0.5
  max_dt: 0.01
materials:
  water: {density: 1000, viscosity: 1.0e-3}
  air: {density: 1.0, viscosity: 1.8e-5}
initial:
  regions:
    - {type: box, material: water, min: [0.0, 0.0], max: [0.2, 0.3]}
boundaries:
  x_min: no_slip
  x_max: no_slip
  z_min: no_slip
  z_max: open
output:
  fields: [gamma, velocity, pressure]
  monitors: [volume, kinetic_energy, linear_iterations]
solver:
  type: two_phase
