# expect: grid.extent[0]: out of range: must be finite
# expect-line: 5
name: broken
grid:
  extent: [.nan, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000}
