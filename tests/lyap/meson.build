# Lyapunov spectra, tangent dynamics and fixed points (issue 4).  Each test
# names in its opening comment the defects it catches and derives its
# tolerances; together they take a few seconds (and stay within the CI
# budget under ASan + UBSan, ~3x slower).
lyap_tests = [
  'test_lyap_linear',
  'test_lyap_tangent',
  'test_lyap_lorenz',
  'test_lyap_sumrule',
  'test_lyap_fixedpoint',
  'test_lyap_methods',
  'test_orbit',
  'test_lyap_stats',   # running estimates, batch means and error bars, row by row
  'test_orbit_budget', # the attractor search's bound on its maps (map_evals)
  'test_lyap_target',  # the stopping rule (target_stderr): stops at its target, is the run of that length
]
foreach t : lyap_tests
  test(t, executable(t, t + '.c', dependencies: [stickslip_dep, libm]),
    suite: 'lyap', timeout: 120)
endforeach
