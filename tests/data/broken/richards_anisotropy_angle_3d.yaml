# expect: richards.soils.sand.anisotropy_angle: anisotropy_angle exists only in 2-D cases
# expect-line: 16
name: broken
grid:
  dimension: 3
  extent: [1.0, 1.0, 1.0]
  cells: [4, 4, 4]
time:
  end: 10.0
solver:
  type: richards
richards:
  soils:
    sand:
      {model: van_genuchten, theta_r: 0.1, theta_s: 0.4, alpha: 3.0, n: 2.0, saturated_conductivity: 1.0e-5,
       anisotropy_angle: 30.0}
  initial: {head: -1.0}
