# The pytest harness, registered so that `meson test` runs all of it (as
# libvips does); ./test.sh runs it directly so that its summary is shown.
test('pytest', python_prog,
  args: ['-m', 'pytest', '-q', meson.current_source_dir()],
  env: {'STICKSLIP_EXE': stickslip_exe.full_path(),
        'PYTHONPATH': meson.project_source_root() / 'python'},
  depends: stickslip_exe,
  suite: 'python',
  timeout: 900)
