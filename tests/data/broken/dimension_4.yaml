# expect: grid.dimension: unsupported dimension 4 (allowed: 2, 3)
# expect-line: 5
name: broken
grid:
  dimension: 4
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000}
