# expect: initial.regions[0].material: material 'sand' is not defined (allowed: water)
# expect-line: 13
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
    - {type: box, material: sand, min: [0, 0], max: [0.5, 0.5]}
