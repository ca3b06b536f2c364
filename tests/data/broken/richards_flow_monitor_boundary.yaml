# expect: output.monitors[1]: monitor 'y_min_outflow': 'y_min' is no boundary of this case (allowed: x_min, x_max, z_min, z_max)
# expect-line: 18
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
output:
  monitors:
    - z_max_inflow_volume
    - y_min_outflow
