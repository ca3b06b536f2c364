# expect: materials.sand.viscosity_max: viscosity_max must be finite and >= viscosity_min
# expect-line: 11
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  sand: {model: constant_friction, density: 1500, friction_angle_deg: 30, viscosity_min: 10,
         viscosity_max: 1}
