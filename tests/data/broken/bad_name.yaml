# expect: name: name 'my case!' has characters outside [A-Za-z0-9_.-]
# expect-line: 3
name: "my case!"
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
materials:
  water: {density: 1000}
