conf = configuration_data()
conf.set_quoted('SS_VERSION', meson.project_version())
conf.set_quoted('SS_PYTHON_DIR', meson.project_source_root() / 'python')
conf.set_quoted('SS_SOURCE_DIR', meson.project_source_root())
configure_file(output: 'ss_config.h', configuration: conf)

libstickslip = library('stickslip',
  'common.c', 'model.c', 'stepper.c', 'rk4.c', 'cvode.c', 'sun_compat.c', 'sun_common.c',
  'trajectory.c', 'section.c', 'event.c', 'gsl_steppers.c', 'sweep.c',
  'tangent.c', 'ortho.c', 'lyapunov.c', 'fixedpoint.c', 'cvode_block.c',
  'nvector_fast.c', 'arkode.c', 'orbit.c', 'dopri5.c', 'rodas4.c', 'expo4.c', 'dopri5_exp.c', 'onestep.c',
  include_directories: inc,
  c_args: ['-DSS_BUILDING_LIBRARY'],
  gnu_symbol_visibility: 'hidden',
  dependencies: [sundials, gsl, libm, dependency('threads')],
  version: ss_abi_version + '.0.0',   # libstickslip.so.N.0.0, soname .so.N
  soversion: ss_abi_version,
  install: true)

stickslip_dep = declare_dependency(link_with: libstickslip,
  include_directories: inc, dependencies: [libm])

subdir('cli')
