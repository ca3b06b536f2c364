# Collapse of a granular column of aspect ratio a = H0/L0 = 6.26 with mu(I) (issue 4 validation):
# Lagree, Staron & Popinet (2011, J. Fluid Mech. 686), reference contact-dynamics grains in
# ../shared/reference/granular/. Scaled units as the reference and the Gerris anchor
# (../shared/anchors/gerris_column626): half-width L0 = 1, H0 = 6.26, g = 1, grain density 1,
# d = 0.04623 (5 mm for H0 = 0.677 m); mu_s = 0.32, mu_2 = 0.60, I0 = 0.4. The column is
# symmetric: x is measured from its axis, which is a free-slip (symmetry) wall. Time t* = t sqrt(g/H0):
# t* = 0.66, 0.95, 1.24, 1.52, 2.28, 2.32 are t = 1.651, 2.377, 3.102, 3.803, 5.705, 5.805.
# Regularisation as the Gerris anchor: viscosity between d^1.5 and 10 (scaled units).
name: lagree_column_a626
grid:
  extent: [12.0, 7.0]
  cells: [192, 112]
time:
  end: 5.805
  cfl: 0.5
  max_dt: 0.01
physics:
  gravity: [0.0, -1.0]
materials:
  grains: {model: mu_of_i, density: 1.0, mu_s: 0.32, mu_2: 0.60, I0: 0.4, grain_diameter: 0.04623,
           grain_density: 1.0, viscosity_min: 0.00994, viscosity_max: 10.0}
  air: {density: 0.001, viscosity: 1.0e-4}
initial:
  regions:
    - {type: box, material: grains, min: [0.0, 0.0], max: [1.0, 6.26]}
boundaries:
  x_min: free_slip
  x_max: free_slip
  z_min: no_slip
  z_max: open
output:
  fields: [gamma, velocity, pressure, viscosity]
  field_interval: 0.5
  monitors: [volume, kinetic_energy, front, linear_iterations, pressure_clipped_cells]
  profile_times: [1.651, 2.377, 3.102, 3.803, 5.705]
solver:
  type: two_phase
