# The steppers (src/steppers, src/core's driver, controller and events):
# test_conformance puts every registered type through ss_stepper.h's
# contract (order, failure contract, events, reset, stats) as its
# capabilities say, with no edit for a new type; the others are each
# method's own properties, sharing stepper_checks.h.
stepper_tests = {
  'test_conformance': 60,   # every registered stepper type against ss_stepper.h's contract
  'test_stepper': 30,       # RK4 and CVODE on known answers, the failure contract, arguments
  'test_rk4_order': 30,     # RK4 is fourth order on a smooth stretch of the model
  'test_agreement': 120,    # RK4 and CVODE reach the model's solution within their own estimates
  'test_arkode': 10,
  'test_h_limit': 30,       # the systems' step limit (ss_system.h's h_limit) and the model's
  # The Rosenbrock stepper RODAS4 (src/steppers/rodas4.c): order, stiffness, the model,
  # events, Jacobians and its contract, through the public interface.
  'test_rodas4': 40,
  # The exponential Runge-Kutta steppers (src/steppers/expo4.c) and dopri5-exp: order
  # stiff and non-stiff, the model, events and the contract.
  'test_expo4': 40,
  # The nonsmooth limit and its event-driven stepper: the Coulomb oscillator's closed
  # form, the borderline stick -> slip -> stick, the transition rules.
  'test_nonsmooth': 30,
}
foreach name, timeout : stepper_tests
  test(name, executable(name, name + '.c', dependencies: [stickslip_dep, libm]),
    suite: 'steppers', timeout: timeout)
endforeach

# The Dormand-Prince stepper: its test evaluates the order conditions from
# the tableau the stepper computes with (src/steppers/dopri5_tableau.h, internal).
test('test_dopri5', executable('test_dopri5', 'test_dopri5.c',
    include_directories: include_directories('../../src/steppers'),
    dependencies: [stickslip_dep, libm]),
  suite: 'steppers', timeout: 30)

# Event location (src/core/event.c and each type's own) through sections of
# the model: ~5 s, so also under the sanitizers in CI.
test('events', executable('test_events', 'test_events.c', dependencies: [stickslip_dep, libm]),
  suite: 'steppers', timeout: 300)

# The limit's monodromy matrix across switches (saltation matrices) and its
# periodic orbits by Newton, against the stick-slip oscillator's closed form
# (GSL for the closed form's matrix exponential and eigenvalues).
test('test_nonsmooth_floquet', executable('test_nonsmooth_floquet', 'test_nonsmooth_floquet.c',
    dependencies: [stickslip_dep, gsl, libm]),
  suite: 'steppers', timeout: 30)

# The limit's coexisting attractors at V0 = 0.015 and 0.025: each found by Newton on
# the k-th return map, its multipliers, and a run started on it stays on it.
test('test_nonsmooth_multistable', executable('test_nonsmooth_multistable',
    'test_nonsmooth_multistable.c', dependencies: [stickslip_dep, libm]),
  suite: 'steppers', timeout: 60)
