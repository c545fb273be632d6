# The C unit tests: one small executable each, suite 'c'.  Each is a
# property that fails when the code is wrong; every tolerance is derived in
# the file's opening comment.  Timeouts are ~10x the CPU time measured on a
# 2-core machine, leaving room for the AddressSanitizer+UBSan CI build (~3x).
c_tests = {
  'test_rk4_order': 30,
  'test_agreement': 120,
  'test_stepper': 30,
  'test_arkode': 10,
  'test_h_limit': 30,   # the systems' step limit (ss_system.h's h_limit) and the model's
  'test_sweep': 60,     # the sweep hand-out (src/analyses/sweep.c) against one section at a time
  'test_conformance': 60,   # every registered stepper type against ss_stepper.h's contract
  'test_stop': 60,      # every hook's stop: SS_STOPPED, nothing leaked, the objects reusable
  'test_api': 10,       # status names, versions, every config's _INIT against its _default()
}
foreach name, timeout : c_tests
  exe = executable(name, name + '.c',
    dependencies: [stickslip_dep, libm],
    build_by_default: true)
  test(name, exe, suite: 'c', timeout: timeout)
endforeach

# The model: its right-hand side, Jacobian and tanh (src/model/model_impl.h, internal).
test('test_jacobian', executable('test_jacobian', 'test_jacobian.c',
    include_directories: include_directories('../../src/model'),
    dependencies: [stickslip_dep, libm],
    build_by_default: true),
  suite: 'c', timeout: 10)

# The Dormand-Prince stepper: its test evaluates the order conditions from
# the tableau the stepper computes with (src/steppers/dopri5_tableau.h, internal).
test('test_dopri5', executable('test_dopri5', 'test_dopri5.c',
    include_directories: include_directories('../../src/steppers'),
    dependencies: [stickslip_dep, libm],
    build_by_default: true),
  suite: 'c', timeout: 30)

# The Rosenbrock stepper RODAS4 (src/steppers/rodas4.c): order, stiffness, the model,
# events, Jacobians and its contract, through the public interface.
test('test_rodas4', executable('test_rodas4', 'test_rodas4.c',
    dependencies: [stickslip_dep, libm],
    build_by_default: true),
  suite: 'c', timeout: 40)

# The exponential Runge-Kutta stepper (src/steppers/expo4.c): order stiff and
# non-stiff, the model, events and its contract.
test('test_expo4', executable('test_expo4', 'test_expo4.c',
    dependencies: [stickslip_dep, libm],
    build_by_default: true),
  suite: 'c', timeout: 40)

# The sweep journal (src/io/journal.c, in the library) against the failure
# contract in its header (include/stickslip/ss_journal.h): records
# read back bitwise, a damaged one skipped, a torn tail cut, a damaged
# header, other settings or builds refused, the lock, a journal written by
# an earlier build (data/journal_format2.partial) resumed.
test('test_journal', executable('test_journal', 'test_journal.c',
    dependencies: [stickslip_dep, libm],
    build_by_default: true),
  args: files('data/journal_format2.partial'),
  suite: 'c', timeout: 30)

# The process state the library must leave alone (STYLE.md): the host's GSL
# error handler, SIGINT's disposition and the locale, after every stepper
# type, the fixed point and the Lyapunov runs, also from two threads at
# once.  GSL directly: the test sets and reads the handler itself.
test('test_process_state', executable('test_process_state', 'test_process_state.c',
    dependencies: [stickslip_dep, gsl, dependency('threads'), libm],
    build_by_default: true),
  suite: 'c', timeout: 60)
