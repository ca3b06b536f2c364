# expect: physics.slope_deg: give either physics.gravity or physics.slope_deg, not both
# expect-line: 13
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000}
physics:
  gravity: [0, -9.81]
  slope_deg: 10
