# Benchmarks, not tests: `meson test --benchmark` runs them, or run
# build/bench/bench_engine directly.  The loop to compare against is
# compiled with the same flags as the library (the project's buildtype).
bench_engine = executable('bench_engine', 'bench_engine.c',
  dependencies: [stickslip_dep, libm],
  build_by_default: true)
benchmark('bench_engine', bench_engine, timeout: 300)

bench_sections = executable('bench_sections', 'bench_sections.c',
  dependencies: [stickslip_dep, libm],
  build_by_default: true)
benchmark('bench_sections', bench_sections, timeout: 1800)
