# expect: boundaries.y_min: y sides exist only in 3-D cases
# expect-line: 13
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000}
boundaries:
  x_min: no_slip
  y_min: no_slip
