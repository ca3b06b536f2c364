# expect: richards.boundaries.z_max.interpolation: interpolation applies to a time series (file)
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
    z_max: {type: flux, value: 1.0e-6, interpolation: step}
