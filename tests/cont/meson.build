# Continuation (issue 17): branches of equilibria and periodic orbits,
# their special points located against analytic ones, and the model's
# branch against the fixed-point solver.  Each test derives its
# tolerances in its opening comment.
cont_tests = [
  'test_cont_equilibria',
  'test_cont_orbits',
]
foreach t : cont_tests
  test(t, executable(t, t + '.c', dependencies: [stickslip_dep, libm]),
    suite: 'cont', timeout: 120)
endforeach
