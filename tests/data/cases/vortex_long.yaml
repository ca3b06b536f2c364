# Like vortex_small but fine and long (several seconds of wall time): for the SIGTERM test.
name: vortex_long
grid:
  extent: [1.0, 1.0]
  cells: [200, 200]
time:
  end: 8.0
  cfl: 0.5
materials:
  water: {density: 1000, viscosity: 1.0e-3}
  air: {density: 1.2, viscosity: 1.8e-5}
initial:
  regions:
    - {type: disk, material: water, centre: [0.5, 0.75], radius: 0.15}
output:
  fields: [gamma]
  field_interval: 0.05
solver:
  type: advection
  advection_scheme: plic
  velocity: {type: single_vortex, period: 8.0}
