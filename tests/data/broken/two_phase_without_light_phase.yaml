# expect: solver 'two_phase' needs a light phase
# expect-line: 13
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000, viscosity: 1.0e-3}
initial:
  regions: [{type: box, material: water, min: [0, 0], max: [0.5, 0.5]}]
solver:
  type: two_phase
