# expect: gate.position: must lie inside the domain, at least one cell from its x sides (0.100000 to 0.900000)
# expect-line: 18
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  sand: {model: constant_friction, density: 1500, friction_angle_deg: 30}
  air: {density: 1.0}
initial:
  regions:
    - {type: box, material: sand, min: [0, 0], max: [0.5, 0.5]}
solver:
  type: two_phase
gate:
  position: 1.5
  motion: uniform
  speed: 1.0
