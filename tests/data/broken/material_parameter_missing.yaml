# expect: materials.mud.yield_stress: missing required key
# expect-line: 10
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  mud: {model: bingham, density: 1800, plastic_viscosity: 2.0}
