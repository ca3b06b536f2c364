# expect: initial.regions[0].points: a polygon needs at least 3 points, got 2
# expect-line: 15
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000}
initial:
  regions:
    - type: polygon
      material: water
      points: [[0, 0], [0.5, 0.5]]
