# expect: time.end: duplicate key
# expect-line: 9
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
  end: 2.0
materials:
  water: {density: 1000}
