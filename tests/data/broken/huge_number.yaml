# expect: time.end: out of range: must be finite
# expect-line: 8
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1e400
materials:
  water: {density: 1000}
