# expect: output.monitors[1]: unknown value 'energy' (allowed: volume, kinetic_energy, front
# expect-line: 14
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000}
output:
  monitors:
    - volume
    - energy
