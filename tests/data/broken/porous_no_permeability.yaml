# expect: porous.regions[0]: a porous region needs one of permeability (m^2), hydraulic_conductivity (m/s) or grain_diameter (m)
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
porous:
  regions:
    - {type: box, min: [0.2, 0.0], max: [0.6, 0.4], porosity: 0.4}
solver: {type: two_phase}
