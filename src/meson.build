conf = configuration_data()
conf.set_quoted('SS_VERSION', meson.project_version())
conf.set_quoted('SS_PYTHON_DIR', meson.project_source_root() / 'python')
conf.set_quoted('SS_SOURCE_DIR', meson.project_source_root())
configure_file(output: 'ss_config.h', configuration: conf)

# The library, one static part a layer, each compiled with the internal
# headers of the layers below it only, so an include that talks upwards
# does not compile (docs/architecture.md has the map):
#   core      status codes, the stepper interface, the one-step driver, events,
#             the FNV-1a digest
#   model     the sliding model, its friction law, the tangent system   (core)
#   steppers  one method a file; sundials/ the SUNDIALS ones        (core, model)
#   parallel  the one thread pool, the MPI hand-out                       (core)
#   analyses  trajectory, section, sweep, Lyapunov, fixed points, orbits (core)
#   io        the HDF5 writer, provenance, the sweep journal            (core)
# Public headers (include/stickslip) are open to every layer: they are the
# interfaces between them.
core_inc = include_directories('core')
model_inc = include_directories('model')
layer_args = ['-DSS_BUILDING_LIBRARY']
# no implicit src/ include: a layer reaches another's internals only as the
# lists below allow (ss_config.h, the build's version, is core's alone)
layer_kw = { 'c_args': layer_args, 'gnu_symbol_visibility': 'hidden', 'pic': true,
             'implicit_include_directories': false }
config_inc = include_directories('.')   # ss_config.h in the build dir

# The layers that integrate (core's driver, the model, the steppers, the
# analyses) at -O3 where the build asks for -O2 (debugoptimized, the
# default): GCC 12 vectorises their loops over the state's components
# there (at -O2 only where no remainder loop is needed).  The arithmetic is
# the same -- no reassociation, no FMA on x86-64's baseline SSE2 -- and so
# are the results: scripts/compare_outputs.py, 39 of 39 cases bitwise the
# same between a whole build at -O2 and at -O3.  Measured: the time average
# of lyapunov (dopri5-exp-tangent, V0 = 0.01, T = 2e4) 0.84 -> 0.75 s of
# CPU, the best of 5 runs each alternated on the loaded machine.  Other
# levels (debug's -O0, release's -O3) are left as the build asks.
compute_kw = layer_kw
if get_option('optimization') == '2'
  compute_kw = layer_kw + { 'override_options': ['optimization=3'] }
endif

# The source revision (ss_source_revision()): `git describe --always --dirty`
# at build time, rerun by every build; "unknown" outside git.  The tree must
# be a checkout of its own: an exported copy unpacked inside another
# repository would otherwise name that repository's commit.
ss_revision_h = vcs_tag(input: 'core/ss_revision.h.in', output: 'ss_revision.h',
  command: ['sh', '-c', 'cd "$1" && test "$(git rev-parse --show-toplevel 2>/dev/null)" = '
            + '"$(pwd -P)" && git describe --always --dirty', 'sh', meson.project_source_root()],
  fallback: 'unknown')

ss_core = static_library('ss_core', ss_revision_h,
  'core/common.c', 'core/stepper.c', 'core/onestep.c', 'core/event.c', 'core/digest.c',
  include_directories: [inc, core_inc, config_inc], dependencies: [libm], kwargs: compute_kw)

ss_model = static_library('ss_model',
  'model/model.c', 'model/tangent.c', 'model/nonsmooth.c',
  include_directories: [inc, core_inc, model_inc], dependencies: [libm], kwargs: compute_kw)

ss_steppers = static_library('ss_steppers',
  'steppers/rk4.c', 'steppers/gsl_steppers.c', 'steppers/dopri5.c', 'steppers/rodas4.c',
  'steppers/expo4.c', 'steppers/dopri5_exp.c', 'steppers/nonsmooth.c',
  'steppers/sundials/cvode.c', 'steppers/sundials/cvode_block.c', 'steppers/sundials/arkode.c',
  'steppers/sundials/sun_compat.c', 'steppers/sundials/sun_common.c',
  'steppers/sundials/nvector_fast.c',
  include_directories: [inc, core_inc, model_inc,
    include_directories('steppers', 'steppers/sundials')],
  dependencies: [sundials, gsl, libm], kwargs: compute_kw)

# The hand-out over MPI ranks with -Dmpi=enabled (dist_mpi.c, the only file
# that includes mpi.h), else threads only (dist_local.c).
ss_parallel = static_library('ss_parallel',
  'parallel/pool.c', 'parallel/dist_common.c',
  mpi.found() ? 'parallel/dist_mpi.c' : 'parallel/dist_local.c',
  include_directories: [inc, core_inc, include_directories('parallel')],
  dependencies: [dependency('threads'), mpi],
  kwargs: layer_kw)

ss_analyses = static_library('ss_analyses',
  'analyses/trajectory.c', 'analyses/section.c', 'analyses/sweep.c', 'analyses/ortho.c',
  'analyses/lyapunov.c', 'analyses/fixedpoint.c', 'analyses/orbit.c',
  'analyses/orbit_map.c', 'analyses/orbit_floquet.c', 'analyses/orbit_newton.c',
  'analyses/orbit_shoot.c', 'analyses/continue_shoot.c',
  'analyses/orbit_search.c', 'analyses/orbit_spectrum.c', 'analyses/nonsmooth_orbit.c',
  'analyses/nonsmooth_lyap.c', 'analyses/nonsmooth_search.c', 'analyses/nonsmooth_fixed.c',
  'analyses/analysis.c',
  'analyses/lyap_sweep.c', 'analyses/lyap_replicas.c',
  'analyses/continue.c', 'analyses/continue_eq.c', 'analyses/continue_orbit.c',
  'analyses/basins.c', 'analyses/transients.c',
  'analyses/continue_job.c', 'analyses/continue_nonsmooth.c',
  'analyses/continue_cascade.c', 'analyses/continue_job_cascade.c',
  include_directories: [inc, core_inc], dependencies: [gsl, libm], kwargs: compute_kw)

# provenance.c asks SUNDIALS, GSL and HDF5 for their versions at run time
ss_io = static_library('ss_io',
  'io/h5out.c', 'io/outpath.c', 'io/journal.c', 'io/provenance.c', 'io/files.c',
  'io/cont_out.c', 'io/files_cascade.c', 'io/journal_header.c',
  include_directories: [inc, core_inc], dependencies: [hdf5, sundials, gsl], kwargs: layer_kw)

libstickslip = library('stickslip',
  link_whole: [ss_core, ss_model, ss_steppers, ss_parallel, ss_analyses, ss_io],
  gnu_symbol_visibility: 'hidden',
  dependencies: [sundials, gsl, hdf5, libm, dependency('threads'), mpi],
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
  # HDF5 (the io layer writes the files) and, built with it, MPI are the
  # library's too since io and the MPI hand-out moved into it: only a static
  # link needs them, no public header includes theirs.
  requires_private: ['gsl >= 2.5', 'hdf5-serial >= 1.10'],
  libraries_private: ss_sundials_libs + ['-lm', '-pthread'])

stickslip_dep = declare_dependency(link_with: libstickslip,
  include_directories: inc, dependencies: [libm])

subdir('cli')

# The Python binding (stickslip._core): a layer above the library like the
# program, public headers only (src/python/meson.build).
subdir('python')
