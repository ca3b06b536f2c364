# Bagnold flow of a mu(I) layer down an incline (issue 4 verification): a layer of depth h = 1 on a
# slope alpha = 0.43 rad, periodic along the slope, no-slip bed, open top (p = 0) at the free
# surface; scaled units g = 1, rho = 1 (Gerris's regression case poiseuille/bagnold: d = 0.04,
# mu_s = 0.38, delta_mu = 0.26, I0 = 0.3). Exact steady profile (../shared/reference/README.md,
# with the air in the pores: friction on the pressure above the air's, rho_a = 1e-3 rho):
#   u(z) = (2/3) (I_a / d) sqrt((1 - rho_a/rho) g cos a) [h^1.5 - (h - z)^1.5],
#   mu(I_a) = tan a / (1 - rho_a/rho).
# Gravity (sin a, -cos a) in the slope's frame. From rest the profile relaxes with an e-folding
# time of about 32: steady to ~2e-5 by t = 350 (tests/integration/bagnold_incline.cpp checks it).
# Incremental splitting: its steady state is the discrete balance itself; the standard one ends
# every step with the along-slope kick g sin(a) dt (+3e-3 at 32 cells), which also shears the bed
# cells (2 g sin(a) dt / dz in |D|): L2 2.8e-2 at 32 cells, 8x Gerris's.
name: bagnold_incline
grid:
  extent: [0.125, 1.0]
  cells: [4, 32]
time:
  end: 350.0
  cfl: 0.5
  max_dt: 0.01
physics:
  gravity: [0.41687080242921076, -0.9089657496748851]
materials:
  grains: {model: mu_of_i, density: 1.0, mu_s: 0.38, mu_2: 0.64, I0: 0.3, grain_diameter: 0.04,
           grain_density: 1.0}
  air: {density: 0.001, viscosity: 1.0e-5}
initial:
  regions:
    - {type: box, material: grains, min: [0.0, 0.0], max: [0.125, 1.0]}
boundaries:
  x_min: periodic
  x_max: periodic
  z_min: no_slip
  z_max: open
output:
  fields: [gamma, velocity, pressure, viscosity]
  field_interval: 50.0
  monitors: [volume, kinetic_energy, linear_iterations]
solver:
  type: two_phase
  pressure_splitting: incremental
