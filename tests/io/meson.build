# The sweep journal (src/io/journal.c) against the failure contract in its
# header (include/stickslip/ss_journal.h): records read back bitwise, a
# damaged one skipped, a torn tail cut, a damaged header, other settings or
# builds refused, the lock, a journal written by an earlier build
# (data/journal_format2.partial) resumed.  The HDF5 files are tested through
# the program (tests/python: test_golden, test_h5_format, test_damage).
test('test_journal', executable('test_journal', 'test_journal.c',
    dependencies: [stickslip_dep, libm]),
  args: files('data/journal_format2.partial'),
  suite: 'io', timeout: 30)
