# expect: initial.regions[0]: disk lies outside the domain: x in [1.9, 2.1]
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
    - {type: disk, material: water, centre: [2.0, 0.5], radius: 0.1}
