# expect: initial.regions[0].profile[1]: x must be strictly ascending: 0.5 follows 0.5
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
    - {type: height, material: water, profile: [[0.5, 0.1], [0.5, 0.2]]}
