# expect: output.fields[1]: unknown value 'temperature' (allowed: gamma, velocity, pressure, density, viscosity
# expect-line: 12
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000}
output:
  fields: [gamma, temperature]
