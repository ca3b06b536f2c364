# expect: solver.pressure_tolerance: out of range
# expect-line: 14
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000, viscosity: 1.0e-3}
  air: {density: 1.0, viscosity: 1.48e-5}
solver:
  type: two_phase
  pressure_tolerance: 0.01
