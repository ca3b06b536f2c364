# expect: richards.boundaries.x_max.patches[0].z: [0.28, 0.32] holds no face centre (the faces are 0.05 m wide along z
# expect-line: 19
name: broken
grid:
  extent: [0.2, 0.5]
  cells: [4, 10]
time:
  end: 10.0
solver:
  type: richards
richards:
  soils:
    sand: {model: van_genuchten, theta_r: 0.1, theta_s: 0.4, alpha: 3.0, n: 2.0, saturated_conductivity: 1.0e-5}
  initial: {head: -1.0}
  boundaries:
    x_max:
      type: no_flow
      patches:
        - {name: sliver, z: [0.28, 0.32], type: seepage}
