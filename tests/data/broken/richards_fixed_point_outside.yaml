# expect: richards.fixed_points[0].at: z = 0.7 lies outside the domain [0, 0.5]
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
  fixed_points:
    - {at: [0.005, 0.7], head: 0.0}
