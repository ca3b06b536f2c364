# Lin (1998) dam break through a porous block of crushed rock (Liu, Lin, Chang & Sakakiyama 1999,
# J. Waterway Port Coastal Ocean Eng. 125; data: ../shared/reference/porous/, copied to
# tests/data/reference/porous/). Tank 0.89 x 0.58 m; reservoir 0 <= x <= 0.29 m filled to 0.35 m,
# released at t = 0 (the gate removed instantly); porous block 0.30 <= x <= 0.59 m over the full
# height (D50 = 15.9 mm, n = 0.49); 0.025 m of still water downstream of the gate.
# Permeability from the grain size by Kozeny-Carman with Ergun's constant,
# k = D50^2 n^3 / (150 (1 - n)^2) = 7.62e-7 m^2 (physics/darcy_forchheimer.hpp; Ergun 1952), and
# the Forchheimer term of eq 5.3 (Fn = 1.75/sqrt(150 n^3), the same Ergun law): no coefficient is
# fitted to the data. 5 mm cells.
name: lin1998_crushed_rock
description: "Lin (1998) dam break through crushed rock, 178 x 116 cells"
grid:
  extent: [0.89, 0.58]
  cells: [178, 116]
time:
  end: 1.95
  cfl: 0.5
  max_dt: 0.005
materials:
  water: {density: 1000, viscosity: 1.0e-3}
  air: {density: 1.0, viscosity: 1.48e-5}
physics:
  heavy_material: water
initial:
  regions:
    - {type: box, material: water, min: [0.0, 0.0], max: [0.29, 0.35]}
    - {type: box, material: water, min: [0.29, 0.0], max: [0.89, 0.025]}
porous:
  regions:
    - {type: box, min: [0.30, 0.0], max: [0.59, 0.58], porosity: 0.49, grain_diameter: 0.0159}
boundaries:
  x_min: no_slip
  x_max: no_slip
  z_min: no_slip
  z_max: open
output:
  fields: [gamma, velocity, pressure, porous_mask, porosity]
  field_interval: 0.05
  monitors: [volume, kinetic_energy, linear_iterations]
  profile_times: [0.35, 0.75, 1.15, 1.55, 1.95]
solver:
  type: two_phase
