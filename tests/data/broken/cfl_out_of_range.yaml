# expect: time.cfl: out of range: must be in (0, 1], got '1.5'
# expect-line: 9
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
  cfl: 1.5
materials:
  water: {density: 1000}
