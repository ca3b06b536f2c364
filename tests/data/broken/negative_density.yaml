# expect: materials.water.density: out of range: must be > 0, got '-1000'
# expect-line: 10
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: -1000}
