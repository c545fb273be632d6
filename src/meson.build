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

# stickslip.pc for programs built outside this tree:
#   cc prog.c $(pkg-config --cflags --libs stickslip)
# The public headers include no GSL or SUNDIALS header, so a shared link
# needs -lstickslip alone (no Requires).  A static link needs what the
# library links: GSL through its gsl.pc (Requires.private), SUNDIALS by -l
# flags (Libs.private: Debian's 6.4.1 ships CMake config files and no .pc
# to require), libm and the threads of the sweep.  HDF5 is the CLI's, not
# the library's.  tests/install/ builds examples/api.c through this file;
# pkg-config --static --libs stickslip gives the static link line.
ss_sundials_libs = ['-lsundials_cvode', '-lsundials_arkode', '-lsundials_nvecserial',
                    '-lsundials_sunmatrixdense', '-lsundials_sunlinsoldense']
import('pkgconfig').generate(
  name: 'stickslip',
  description: 'The 4-DOF stick-slip friction model of Grzelczyk, Awrejcewicz & Kudra: '
    + 'its model, steppers and analyses',
  # Flags, not the library object: from the object Meson would add its
  # SUNDIALS dependency again as the paths of the shared objects.
  libraries: ['-L${libdir}', '-lstickslip'],
  requires_private: ['gsl >= 2.5'],
  libraries_private: ss_sundials_libs + ['-lm', '-pthread'])

stickslip_dep = declare_dependency(link_with: libstickslip,
  include_directories: inc, dependencies: [libm])

subdir('cli')
