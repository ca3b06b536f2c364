#!/usr/bin/python3
"""Writes the dry granular experiment cases of issue 4 into cases/ (Rebillout, Evangelista,
Mangeney; parameters from Tables 4.1-4.2 of Pophet 2019). Edit here, rerun, commit the YAML:
  scripts/make_granular_cases.py
"""
import os

CASES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cases")
def write(name, text):
    open(os.path.join(CASES, f'{name}.yaml'), 'w').write(text)

# --- Rebillout ---
for h0, v0 in [(0.2,9),(0.3,9),(0.4,9),(0.4,1.5),(0.4,3),(0.4,5),(0.4,None)]:
    tag = f"h0{int(h0*10)}_" + (f"gate{str(v0).replace('.','p')}" if v0 else "no_gate")
    gate = (f"""gate:
  position: 0.0
  motion: two_stage
  acceleration_time: 0.013
  speed: {v0}
""" if v0 else """gate:
  position: 0.0
  motion: instantaneous
""")
    desc = f"gate lifted with eq 4.21 (t0 = 0.013 s, v0 = {v0} m/s)" if v0 else "gate removed at t = 0 (sudden release)"
    write(f"rebillout_{tag}", f"""# Dry granular dam break of Rebillout et al. (dissertation §4.8, Tables 4.1-4.2): PET pellets
# (d = 2.867 mm, grain density 1422 kg/m3, solid fraction 0.66, bulk density 938 kg/m3), constant
# friction mu = 0.56 (friction angle atan 0.56 = 29.249 deg), column H0 = {h0} m filling the full
# 3.24 m reservoir (x < 0); {desc}.
# 7.5 mm cells, no-slip bed (as the dissertation), to t = 1.5 s (the deposit). Profiles at the
# times of Fig 4.5. Viscosity floor rho sqrt(g) d^1.5 = 0.451 Pa s, the grain-scale floor of
# Lagree et al. (2011) and the Gerris mu(I) example (keeps the thin front from acting as water). Plot: scripts/plot_run.py runs/rebillout_{tag} --xlim=-1,1.3
name: rebillout_{tag}
grid:
  origin: [-3.24, 0.0]
  extent: [4.5, 0.5025]
  cells: [600, 67]
time:
  end: 1.5
  cfl: 0.5
  max_dt: 0.002
physics:
  slope_deg: 0.0
materials:
  pet: {{model: constant_friction, density: 938.0, friction_angle_deg: 29.249,
        viscosity_min: 0.451}}
  air: {{density: 1.2, viscosity: 1.8e-5}}
initial:
  regions:
    - {{type: box, material: pet, min: [-3.24, 0.0], max: [0.0, {h0}]}}
boundaries:
  x_min: no_slip
  x_max: no_slip
  z_min: no_slip
  z_max: open
{gate}output:
  fields: [gamma, velocity, pressure, viscosity, strain_rate, yield_function]
  field_interval: 0.1
  monitors: [volume, kinetic_energy, front, gate_lip, linear_iterations, pressure_clipped_cells]
  profile_times: [0.02, 0.04, 0.18, 0.28, 0.5, 0.64, 0.75, 1.5]
solver:
  type: two_phase
""")

# --- Evangelista ---
sands = {"a": (0.2e-3, 2680, 0.47, 1259.6, 0.5), "b": (1.6e-3, 2560, 0.57, 1459.2, 0.6)}
for s, (d, rho_s, phi, rho, L) in sands.items():
    for h0 in (0.2, 0.3):
        name = f"evangelista_sand_{s}_h0{int(h0*10)}"
        length = L + 1.0
        write(name, f"""# Dry granular dam break of Evangelista et al. (dissertation §4.9, Tables 4.1-4.2): sand {s.upper()}
# (d = {d*1e3:g} mm, grain density {rho_s} kg/m3, solid fraction {phi}, bulk density {rho} kg/m3),
# constant friction mu = 0.65 (atan 0.65 = 33.024 deg), column H0 = {h0} m, L = {L} m against the
# upstream wall, sudden release (no gate), 5 mm cells, no-slip bed, to t = 1.5 s.
# Viscosity floor rho sqrt(g) d^1.5 (the grain-scale floor of Lagree et al. 2011).
name: {name}
grid:
  extent: [{length:g}, {h0 + 0.05:g}]
  cells: [{round(length/0.005)}, {round((h0+0.05)/0.005)}]
time:
  end: 1.5
  cfl: 0.5
  max_dt: 0.002
materials:
  sand: {{model: constant_friction, density: {rho}, friction_angle_deg: 33.024,
         viscosity_min: {rho*9.81**0.5*d**1.5:.4g}}}
  air: {{density: 1.2, viscosity: 1.8e-5}}
initial:
  regions:
    - {{type: box, material: sand, min: [0.0, 0.0], max: [{L}, {h0}]}}
boundaries:
  x_min: no_slip
  x_max: no_slip
  z_min: no_slip
  z_max: open
output:
  fields: [gamma, velocity, pressure, viscosity, strain_rate, yield_function]
  field_interval: 0.1
  monitors: [volume, kinetic_energy, front, linear_iterations, pressure_clipped_cells]
  profile_times: [0.1, 0.2, 0.3, 0.4, 0.6, 1.0, 1.5]
solver:
  type: two_phase
""")

# --- Mangeney ---
def mangeney_mui(mu_s, mu_2, i0):
    return (f"{{model: mu_of_i, density: 1550.0, mu_s: {mu_s}, mu_2: {mu_2}, I0: {i0},\n"
            "           grain_diameter: 0.7e-3, grain_density: 2500.0, viscosity_min: 0.0899}")

def mangeney_case(name, header, grid, column, side_walls, fields, slope, beads):
    """The case text shared by the 2-D and 3-D runs: `grid` the grid section's lines, `column` the
    column's min/max, `side_walls` the y sides (3-D), `fields` the output fields."""
    return f"""{header}
name: {name}
grid:
{grid}
time:
  end: 1.2
  cfl: 0.5
  max_dt: 0.002
physics:
  slope_deg: {slope}.0
materials:
  beads: {beads}
  air: {{density: 1.2, viscosity: 1.8e-5}}
initial:
  regions:
    - {{type: box, material: beads, {column}}}
boundaries:
  x_min: no_slip
  x_max: open
{side_walls}  z_min: no_slip
  z_max: open
gate:
  position: 0.0
  motion: uniform
  speed: 2.3
output:
  fields: [{fields}]
  field_interval: 0.1
  monitors: [volume, kinetic_energy, front, gate_lip, linear_iterations, pressure_clipped_cells]
  profile_times: [0.06, 0.1, 0.2, 0.3, 0.4, 0.6, 0.8, 1.2]
solver:
  type: two_phase
"""

# (slope, model, (mu_s, mu_2, I0), name suffix): the four slopes with both models, and at 0 deg the
# mu(I) sensitivity sweeps of §4.10.1 (Fig 4.13), one parameter at a time to the ends of its range.
MANGENEY_MUI = (0.48, 0.73, 0.279)
MANGENEY_RUNS = [(slope, model, MANGENEY_MUI, "") for slope in (0, 10, 16, 22)
                 for model in ("mu_of_i", "constant")]
MANGENEY_RUNS += [(0, "mu_of_i", (0.38, 0.73, 0.279), "_mus038"),
                  (0, "mu_of_i", (0.48, 0.68, 0.279), "_mu2068"),
                  (0, "mu_of_i", (0.48, 0.78, 0.279), "_mu2078"),
                  (0, "mu_of_i", (0.48, 0.73, 0.4), "_i004")]
for slope, model, (mu_s, mu_2, i0), suffix in MANGENEY_RUNS:
    name = f"mangeney_slope{slope}_{'mui' if model=='mu_of_i' else 'constant'}{suffix}"
    beads = mangeney_mui(mu_s, mu_2, i0) if model == "mu_of_i" else \
        "{model: constant_friction, density: 1550.0, friction_angle_deg: 25.641,\n           viscosity_min: 0.0899}"
    sweep = ("# Sensitivity sweeps of §4.10.1: edit mu_s (0.38-0.48), mu_2 (0.68-0.78), I0 (0.279-0.4)." if not suffix else
             "# One run of the sensitivity sweeps of §4.10.1 (Fig 4.13); compare with mangeney_slope0_mui:\n"
             "# scripts/plot_run.py runs/mangeney_slope0_mui runs/" + name + " --xlim=-0.2,0.4")
    length = 1.0 + 0.2 + 0.04 * slope
    header = f"""# Dry granular collapse of Mangeney et al. (dissertation §4.10, Tables 4.1-4.2): glass beads
# (d = 0.7 mm, grain density 2500 kg/m3, solid fraction 0.62, bulk density 1550 kg/m3), column
# H0 = 0.14 m, L = 0.2 m behind a gate at x = 0 lifted at 2.3 m/s (uniform), channel slope
# {slope} deg (gravity rotated), 2.5 mm cells, no-slip bed, to t = 1.2 s. Viscosity floor
# rho sqrt(g) d^1.5 = 0.0899 Pa s (the grain-scale floor of Lagree et al. 2011).
# Rheology: {f'mu(I) with (mu_s, mu_2, I0) = ({mu_s}, {mu_2}, {i0})' if model=='mu_of_i' else 'constant friction mu = 0.48 (atan 0.48 = 25.641 deg)'}.
{sweep}"""
    grid = f"  origin: [-0.2, 0.0]\n  extent: [{length:g}, 0.16]\n  cells: [{round(length/0.0025)}, 64]"
    write(name, mangeney_case(name, header, grid, "min: [-0.2, 0.0], max: [0.0, 0.14]", "",
                              "gamma, velocity, pressure, viscosity, strain_rate, inertial_number, yield_function",
                              slope, beads))

# --- Mangeney in 3-D: the 0.1 m wide channel of Table 4.1 with its side walls ---
write("mangeney_slope0_mui_3d", mangeney_case(
    "mangeney_slope0_mui_3d",
    """# Dry granular collapse of Mangeney et al. in 3-D (dissertation §4.10, Tables 4.1-4.2): glass
# beads, mu(I) (0.48, 0.73, 0.279), column H0 = 0.14 m, L = 0.2 m across the whole 0.1 m channel
# width (Table 4.1), gate at x = 0 lifted at 2.3 m/s, 0 deg, no-slip bed and no-slip side walls
# (y_min/y_max: free_slip gives the 2-D run, as two_phase_checks shows on a channel), 5 mm cells
# (120 x 20 x 32), to t = 1.2 s; about 2 minutes on 1 core. The channel is cut at x = 0.4 m
# (the 2-D front stops at 0.24 m). Plot: scripts/plot_run.py runs/mangeney_slope0_mui_3d""",
    "  dimension: 3\n  origin: [-0.2, 0.0, 0.0]\n  extent: [0.6, 0.1, 0.16]\n  cells: [120, 20, 32]",
    "min: [-0.2, 0.0, 0.0], max: [0.0, 0.1, 0.14]", "  y_min: no_slip\n  y_max: no_slip\n",
    "gamma, velocity, pressure, viscosity", 0, mangeney_mui(*MANGENEY_MUI)))
