# expect: richards.boundaries.z_max.type: unknown value 'dirichlet' (allowed: no_flow, head, total_head, flux, seepage, atmospheric)
# expect-line: 16
name: broken
grid:
  extent: [0.01, 0.5]
  cells: [1, 10]
time:
  end: 10.0
solver:
  type: richards
richards:
  soils:
    sand: {model: van_genuchten, theta_r: 0.1, theta_s: 0.4, alpha: 3.0, n: 2.0, saturated_conductivity: 1.0e-5}
  initial: {head: -1.0}
  boundaries:
    z_max: {type: dirichlet, value: 0.0}
