# expect: porous.regions[0].hydraulic_conductivity: give either permeability or hydraulic_conductivity, not both (got '0.00851' here and '8.7e-10' at line 19)
# expect-line: 20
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
    - type: box
      min: [0.2, 0.0]
      max: [0.6, 0.4]
      porosity: 0.422
      permeability: 8.7e-10
      hydraulic_conductivity: 8.51e-3
solver: {type: two_phase}
