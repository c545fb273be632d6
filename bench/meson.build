# Benchmarks, not tests: `meson test --benchmark` runs them, or run
# build/bench/bench_engine directly.  The loop to compare against is
# compiled with the same flags as the library (the project's buildtype).
bench_engine = executable('bench_engine', 'bench_engine.c',
  include_directories: include_directories('../src/model'),   # model_impl.h
  dependencies: [stickslip_dep, libm],
  build_by_default: true)
benchmark('bench_engine', bench_engine, timeout: 300)

bench_sections = executable('bench_sections', 'bench_sections.c',
  dependencies: [stickslip_dep, libm],
  build_by_default: true)
benchmark('bench_sections', bench_sections, timeout: 1800)

# Table 1 at the paper's settings: the paper's method against the fast one
# (issue 4; issue 16: the default's dopri5-exp).  Full run ~15-20 min on 2 cores;
# --chaotic the four chaotic rows; --subset 0.1 ~3 min; --methods.
bench_lyapunov = executable('bench_lyapunov', 'bench_lyapunov.c',
  dependencies: [stickslip_dep, libm, dependency('threads')],
  build_by_default: true)
benchmark('bench_lyapunov', bench_lyapunov, args: ['--subset', '0.1'], timeout: 1800)

# The work-precision and stability study (issue 5): the C half; the one
# command is bench/work_precision.py (README, "Which integrator").
bench_work_precision = executable('bench_work_precision', 'bench_work_precision.c',
  dependencies: [stickslip_dep, gsl, libm],
  build_by_default: true)
benchmark('work_precision', python_prog,
  args: [meson.current_source_dir() / 'work_precision.py', '--quick',
         '--bench', bench_work_precision.full_path(),
         '--out', meson.current_build_dir() / 'work_precision'],
  depends: bench_work_precision, timeout: 1800)

# The work-precision chart of Lyapunov spectra on Table 1's chaotic rows and
# the calibration of their error bars (issue 16; ~25 min of CPU; data/lyap_chart).
bench_lyap_chart = executable('bench_lyap_chart', 'bench_lyap_chart.c',
  dependencies: [stickslip_dep, libm, dependency('threads')],
  build_by_default: true)

# The writer's cost on a sweep or a map (docs/hdf5-layout.md, "Compression"):
# bench_h5write IN.h5 OUT.h5 [REPS], IN.h5 from `stickslip bifurcation` or
# `lyapunov-sweep`.
bench_h5write = executable('bench_h5write', 'bench_h5write.c',
  dependencies: [stickslip_dep, hdf5],
  build_by_default: true)

# Single against multiple shooting on the long orbits at V0 = 0.03 (88
# crossings) and 0.032 (8), side by side in one run (issue 17;
# docs/cli.md, `continue`): build/bench/bench_shoot [V0 ...] [--segments S,..].
executable('bench_shoot', 'bench_shoot.c', dependencies: [stickslip_dep, libm],
  build_by_default: true)

# The limit's attractor search with and without the maps' budget (issue 18;
# Table 1's V0 by default, ~1 s; any V0 as arguments).
bench_nonsmooth_budget = executable('bench_nonsmooth_budget', 'bench_nonsmooth_budget.c',
  dependencies: [stickslip_dep],
  build_by_default: true)
