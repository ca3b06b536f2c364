# expect: initial.regions[0].type: polygon regions exist only in 2-D cases
# expect-line: 14
name: broken
grid:
  dimension: 3
  extent: [1, 1, 1]
  cells: [4, 4, 4]
time:
  end: 1.0
materials:
  water: {density: 1000}
initial:
  regions:
    - type: polygon
      material: water
      points: [[0, 0], [0.5, 0], [0.5, 0.5]]
