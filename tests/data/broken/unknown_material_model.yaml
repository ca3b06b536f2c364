# expect: materials.water.model: unknown value 'bingham' (allowed: newtonian)
# expect-line: 10
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {model: bingham, density: 1000}
