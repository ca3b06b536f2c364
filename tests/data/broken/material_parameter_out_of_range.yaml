# expect: grain_diameter
# expect-line: 10
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  beads: {model: mu_of_i, density: 1550, mu_s: 0.48, mu_2: 0.73, I0: 0.279, grain_diameter: -0.7e-3, grain_density: 2500}
