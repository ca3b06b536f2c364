# expect: grid.extent: missing required key
# expect-line: 4
name: broken
grid:
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000}
