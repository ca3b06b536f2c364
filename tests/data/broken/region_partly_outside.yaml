# expect: initial.regions[1]: box is partly outside the domain: z in [0.5, 1.5]
# expect-line: 14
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
    - {type: box, material: water, min: [0, 0], max: [0.5, 0.5]}
    - {type: box, material: water, min: [0, 0.5], max: [0.5, 1.5]}
