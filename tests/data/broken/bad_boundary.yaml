# expect: boundaries.x_min: unknown value 'sticky' (allowed: no_slip, free_slip, open, periodic, coulomb_slip)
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
  x_min: sticky
