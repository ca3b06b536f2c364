# expect: materials.water.friction: unknown key (allowed: model, density, viscosity)
# expect-line: 10
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000, friction: 0.5}
