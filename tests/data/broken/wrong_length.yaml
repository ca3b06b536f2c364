# expect: grid.extent: expected a list of 2 numbers, got a list of 3
# expect-line: 5
name: broken
grid:
  extent: [1.0, 1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000}
