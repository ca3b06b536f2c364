# expect: grid.cells[1]: out of range: must be in [1, 100000], got '3000000000'
# expect-line: 6
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 3000000000]
time:
  end: 1.0
materials:
  water: {density: 1000}
