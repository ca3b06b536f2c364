# expect: richards: the richards section needs solver type 'richards' (solver.type is 'advection')
# expect-line: 9
name: broken
grid:
  extent: [1.0, 1.0]
  cells: [10, 10]
time:
  end: 1.0
richards:
  soils: {}
