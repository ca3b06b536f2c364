# expect: grid.cells[1]: out of range
# expect-line: 6
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 0]
time:
  end: 1.0
materials:
  water: {density: 1000}
