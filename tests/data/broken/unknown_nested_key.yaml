# expect: grid.cellz: unknown key (allowed: dimension, origin, extent, cells)
# expect-line: 6
name: broken
grid:
  extent: [1.0, 1.0]
  cellz: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000}
