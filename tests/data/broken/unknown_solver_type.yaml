# expect: unknown value 'navier_stokes' (allowed: advection, two_phase
# expect-line: 12
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000}
solver:
  type: navier_stokes
