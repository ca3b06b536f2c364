# expect: output.profile_times[2]: profile times must be ascending: 0.2 follows 0.5
# expect-line: 12
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000}
output:
  profile_times: [0.1, 0.5, 0.2]
