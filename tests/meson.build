subdir('section')
subdir('c')
subdir('io')
subdir('lyap')
subdir('mpi')
subdir('python')
test('example_api', executable('example_api', '../examples/api.c', dependencies: stickslip_dep),
  suite: 'c')
subdir('install')
