# expect: materials.water.model: unknown value 'bingam' (allowed: newtonian, herschel_bulkley, bingham, constant_friction, mu_of_i, saturated_mixture, saturated_mixture_mu_of_i)
# expect-line: 10
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {model: bingam, density: 1000}
