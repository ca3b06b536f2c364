# expect: grid.cells[0]: out of range: must be in [1, 100000], got '-10'
# expect-line: 6
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [-10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000}
