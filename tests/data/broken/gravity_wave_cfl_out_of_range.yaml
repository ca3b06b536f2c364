# expect: time.gravity_wave_cfl: out of range: must be in (0, 2], got '2.5'
# expect-line: 9
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
  gravity_wave_cfl: 2.5
materials:
  water: {density: 1000}
