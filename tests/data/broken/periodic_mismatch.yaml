# expect: boundaries.x_min: periodic on x_min requires x_max to be periodic too
# expect-line: 12
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000}
boundaries:
  x_min: periodic
  x_max: open
