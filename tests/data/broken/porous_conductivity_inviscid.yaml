# expect: porous.regions[0].hydraulic_conductivity: hydraulic_conductivity needs a newtonian heavy material with viscosity > 0 (the pore fluid), got 'water'
# expect-line: 15
name: broken
grid:
  extent: [1.0, 0.5]
  cells: [10, 5]
time:
  end: 1.0
materials:
  water: {density: 1000}
  air: {density: 1.0, viscosity: 1.8e-5}
physics: {heavy_material: water}
porous:
  regions:
    - {type: box, min: [0.2, 0.0], max: [0.6, 0.4], porosity: 0.4, hydraulic_conductivity: 0.01}
solver: {type: two_phase}
