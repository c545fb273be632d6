# The output layer's contract (include/stickslip/ss_io.h) that the commands'
# files do not show alone: units required at commit, the filters, the
# provenance's versions (issue 15).  HDF5 directly: the test reads the file.
test('test_h5out', executable('test_h5out', 'test_h5out.c',
    dependencies: [stickslip_dep, hdf5],
    build_by_default: true),
  suite: 'c', timeout: 30)
