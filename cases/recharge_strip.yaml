# A recharge strip over part of a slab's top (Richards, 2-D): a 100 m x 10 m slab of loam on an
# impervious base, drained by ditches at both ends held at 5 m (total head), its top closed
# except the strip x in [25, 45] m (nearer the x_min ditch), a patch of the top with a flux
# series (cases/data/recharge_strip_rate.csv: an infiltration basin at 3e-7 m/s, 26 mm/day, for
# 90 days, rested for 90, twice). The water table mounds under the strip while it is fed and
# relaxes while it rests; the nearer ditch takes more of the water; the strip's inflow, the
# ditches' outflows and the storage change close the water balance. Two 180-day cycles;
# phreatic surfaces every 30 days. Plots: scripts/plot_groundwater.py runs/recharge_strip
name: recharge_strip
description: "Recharge strip over part of a slab's top, as a flux patch with a series (Richards)"
grid:
  extent: [100.0, 10.0]
  cells: [100, 40]
time:
  end: 31104000                        # 360 days
  max_dt: 432000                       # 5 days
  initial_dt: 100
solver:
  type: richards
richards:
  soils:
    loam: {model: van_genuchten, theta_r: 0.05, theta_s: 0.40, alpha: 2.0, n: 2.0,
           saturated_conductivity: 1.0e-5}
  initial: {total_head: 5.0}           # at rest at the ditches' level
  boundaries:
    x_min: {type: total_head, value: 5.0}
    x_max: {type: total_head, value: 5.0}
    z_max:
      type: no_flow
      patches:
        - {name: strip, x: [25, 45], type: flux, file: data/recharge_strip_rate.csv,
           interpolation: step}
  profiles:
    - {name: strip_centre, x: 35.0}
output:
  fields: [h, saturation, darcy_flux]
  field_interval: 7776000
  profile_times: [0, 2592000, 5184000, 7776000, 10368000, 12960000, 15552000, 18144000,
                  20736000, 23328000, 25920000, 28512000, 31104000]
  monitor_interval: 86400
  monitors: [mass_balance, balance_residual, storage_change, strip_inflow, x_min_outflow,
             x_max_outflow, strip_inflow_volume, x_min_outflow_volume, x_max_outflow_volume,
             water_volume, nonlinear_iterations, substeps]
