# The installed library as an outside program sees it: meson install into a
# temporary DESTDIR, then examples/api.c compiled with the installed
# stickslip.pc's flags alone and run (test_install.sh says what it checks).
# Suite 'install': ~1 s on the 2-core machine (the compile and the CVODE run).
test('install_pkgconfig', find_program('test_install.sh'),
  args: [meson.project_build_root(), meson.project_source_root() / 'examples' / 'api.c'],
  env: {'CC': cc.cmd_array()[0], 'PKG_CONFIG': find_program('pkg-config').full_path()},
  depends: [libstickslip],
  suite: 'install', timeout: 120, is_parallel: false)
