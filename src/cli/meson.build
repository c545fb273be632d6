# How sweeps spread their values (dist.h): over MPI ranks with -Dmpi=enabled
# (mpi_sweep.c, the only file that includes mpi.h), else threads only.
dist_src = mpi.found() ? ['../parallel/dist_mpi.c'] : ['../parallel/dist_local.c']

stickslip_exe = executable('stickslip',
  'main.c', 'opts.c', 'common.c', 'run.c', 'cmd_trajectory.c', 'cmd_reproduce.c',
  'cmd_section.c', 'cmd_bifurcation.c',
  'cmd_lyapunov.c', 'cmd_fixed_point.c', 'table1_scene.c',
  '../parallel/farm.c', 'cmd_lyapunov_sweep.c', 'sweep_cli.c', dist_src,
  c_args: ['-DSS_DEFAULT_PYTHON="' + python_prog.full_path() + '"'],
  include_directories: include_directories('..', '.', '../parallel'),
  dependencies: [stickslip_dep, dependency('threads'), mpi],
  install: true)
