# expect: solver 'two_phase' supports only newtonian materials so far; 'beads' is mu_of_i
# expect-line: 14
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  beads: {model: mu_of_i, density: 1550, mu_s: 0.48, mu_2: 0.73, I0: 0.279, grain_diameter: 0.7e-3, grain_density: 2500}
  air: {density: 1.0, viscosity: 1.8e-5}
initial:
  regions: [{type: box, material: beads, min: [0, 0], max: [0.5, 0.5]}]
solver:
  type: two_phase
