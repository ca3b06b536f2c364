# expect: porous.regions: porous media need solver.pressure_splitting standard or incremental (it is 'projected')
# expect-line: 15
name: broken
grid:
  extent: [1.0, 0.5]
  cells: [10, 5]
time:
  end: 1.0
materials:
  water: {density: 1000, viscosity: 1.0e-3}
  air: {density: 1.0, viscosity: 1.8e-5}
physics: {heavy_material: water}
solver: {type: two_phase, pressure_splitting: projected}
porous:
  regions:
    - {type: box, min: [0.2, 0.0], max: [0.6, 0.4], porosity: 0.4, permeability: 1e-9}
