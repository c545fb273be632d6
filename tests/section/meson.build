# Event location and sections (issue 3).  Suite 'section': run by
# ./test.sh; ~5 s, so also under the sanitizers in CI.
test('events', executable('test_events', 'test_events.c', dependencies: stickslip_dep),
  suite: 'section', timeout: 300)
