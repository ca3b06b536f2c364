# expect: initial.regions[0].profile[0]: height lies outside the domain: z = 1.5
# expect-line: 16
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
    - type: height
      material: water
      profile:
        - [0.0, 1.5]
