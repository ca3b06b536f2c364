# expect: time.end: missing required key
# expect-line: 7
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  cfl: 0.5
materials:
  water: {density: 1000}
