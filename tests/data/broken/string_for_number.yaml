# expect: time.end: expected a number, got 'abc'
# expect-line: 8
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: abc
materials:
  water: {density: 1000}
