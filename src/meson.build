conf = configuration_data()
conf.set_quoted('SS_VERSION', meson.project_version())
conf.set_quoted('SS_PYTHON_DIR', meson.project_source_root() / 'python')
conf.set_quoted('SS_SOURCE_DIR', meson.project_source_root())
configure_file(output: 'ss_config.h', configuration: conf)

libstickslip = library('stickslip',
  'core/common.c', 'core/stepper.c', 'core/onestep.c', 'core/event.c',
  'model/model.c', 'model/tangent.c',
  'steppers/rk4.c', 'steppers/gsl_steppers.c', 'steppers/dopri5.c', 'steppers/rodas4.c',
  'steppers/expo4.c', 'steppers/dopri5_exp.c',
  'steppers/sundials/cvode.c', 'steppers/sundials/cvode_block.c', 'steppers/sundials/arkode.c',
  'steppers/sundials/sun_compat.c', 'steppers/sundials/sun_common.c',
  'steppers/sundials/nvector_fast.c',
  'analyses/trajectory.c', 'analyses/section.c', 'analyses/sweep.c', 'analyses/ortho.c',
  'analyses/lyapunov.c', 'analyses/fixedpoint.c', 'analyses/orbit.c',
  'analyses/orbit_map.c', 'analyses/orbit_floquet.c', 'analyses/orbit_newton.c',
  'analyses/orbit_search.c', 'analyses/orbit_spectrum.c',
  'parallel/pool.c',
  'io/h5out.c', 'io/journal.c', 'io/provenance.c',
  include_directories: [inc, include_directories('core', 'model', 'steppers',
    'steppers/sundials')],
  c_args: ['-DSS_BUILDING_LIBRARY'],
  gnu_symbol_visibility: 'hidden',
  dependencies: [sundials, gsl, hdf5, libm, dependency('threads')],
  version: meson.project_version(),
  install: true)

stickslip_dep = declare_dependency(link_with: libstickslip,
  include_directories: inc, dependencies: [libm])

subdir('cli')
