# The a = 6.26 column's front at the reference times of the contact-dynamics grains (issue 4):
#   awk -F, -v reference=SUMMARY.csv -f scripts/column_fronts.awk MONITORS.csv
# SUMMARY.csv: ../shared/reference/granular/column_a6.26_contact_dynamics_summary.csv (t*, and the
# contiguous front in column 3); MONITORS.csv: time in column 1 and a column named "front" (scaled
# units, t = t* sqrt(6.26)). Prints "tstar front grains samples" per reference time: the front is the
# least-squares line through the samples within t +- 0.1, evaluated at t ("nan" with fewer than 2),
# so that no single sample of a monitor that moves in small steps decides.
BEGIN {
  while ((getline line < reference) > 0) {
    split(line, f, ","); if (f[1] == "tstar" || f[1] + 0 == 0) continue
    n++; tstar[n] = f[1] + 0; grains[n] = f[3] + 0
  }
}
NR == 1 { for (c = 1; c <= NF; c++) if ($c == "front") fc = c; next }
{
  for (k = 1; k <= n; k++) {
    d = $1 - tstar[k] * sqrt(6.26)
    if (d >= -0.1 && d <= 0.1) { count[k]++; sd[k] += d; sf[k] += $fc; sdd[k] += d * d; sdf[k] += d * $fc }
  }
}
END {
  for (k = 1; k <= n; k++) {
    if (count[k] < 2) { print tstar[k], "nan", grains[k], count[k] + 0; continue }
    slope = (count[k] * sdf[k] - sd[k] * sf[k]) / (count[k] * sdd[k] - sd[k] * sd[k])
    print tstar[k], (sf[k] - slope * sd[k]) / count[k], grains[k], count[k]
  }
}
