# The analyses (src/analyses): the sweep hand-out against one section at a
# time; Lyapunov spectra, their statistics and the sum rule on known answers
# (linear systems, Lorenz, fixed points of the model); periodic orbits and
# fixed points found directly; every hook's stop (SS_STOPPED).  Together a
# few seconds (and within the CI budget under ASan + UBSan, ~3x slower).
analysis_tests = {
  'test_sweep': 60,            # ss_sweep_run against one section at a time
  'test_stop': 60,             # every hook's stop: SS_STOPPED, nothing leaked, objects reusable
  'test_lyap_linear': 120,
  'test_lyap_lorenz': 120,
  'test_lyap_sumrule': 120,
  'test_lyap_fixedpoint': 120,
  'test_lyap_methods': 120,
  'test_orbit': 120,
  'test_lyap_stats': 120,      # running estimates, batch means and error bars, row by row
  'test_orbit_budget': 120,    # the attractor search's bound on its maps (map_evals)
  'test_lyap_target': 120,     # the stopping rule (target_stderr): stops at its target, is the run of that length
  'test_lyap_replicas': 120,   # independent realizations: pooled error bars, threads-independent bits
}
foreach name, timeout : analysis_tests
  test(name, executable(name, name + '.c', dependencies: [stickslip_dep, libm]),
    suite: 'analyses', timeout: timeout)
endforeach

# Continuation (issue 17): branches of equilibria and periodic orbits,
# their special points located against analytic ones, and the model's
# branch against the fixed-point solver; multiple shooting on an explicit
# orbit with a multiplier 1e14 (test_orbit_shoot); the cascade of period
# doublings of a flow whose return map is the Henon map (test_cont_cascade).
# Each test derives its tolerances in its opening comment.
# test_cont_nonsmooth: the limit's (issue 18): a stick-slip belt
# oscillator's closed form, the fixed-point and orbit solvers, the smooth
# model's Hopf point, contact lost.
foreach t : ['test_cont_equilibria', 'test_cont_orbits', 'test_cont_nonsmooth', 'test_orbit_shoot',
  'test_cont_cascade']
  test(t, executable(t, t + '.c', dependencies: [stickslip_dep, libm]),
    suite: 'analyses', timeout: 120)
endforeach

# Basins of attraction and transient lengths (issue 17): two limit cycles
# with an analytic boundary, two nodes, exact exponential quantiles, a
# system with a known escape rate; 1 and 2 threads bitwise the same.
test('test_basins', executable('test_basins', 'test_basins.c',
  dependencies: [stickslip_dep, libm]), suite: 'analyses', timeout: 120)

# The limit's time-average Lyapunov spectrum (issue 18): a periodic orbit's
# Floquet exponents and an equilibrium's eigenvalues (GSL), the sum rule of
# the seven finite exponents, the smooth model at eps = 1e-5 within error bars.
test('test_nonsmooth_lyap', executable('test_nonsmooth_lyap', 'test_nonsmooth_lyap.c',
  dependencies: [stickslip_dep, gsl, libm]), suite: 'analyses', timeout: 120)
