# expect: grid.cells[0]: expected an integer, got '10.5'
# expect-line: 6
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10.5, 10]
time:
  end: 1.0
materials:
  water: {density: 1000}
