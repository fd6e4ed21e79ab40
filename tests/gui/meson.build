# The GUI test: the real editor under Xvfb, driven by xdotool (suite 'gui').
if have_gui
  python3 = find_program('python3')
  gui_env = environment()
  gui_env.set('CREASE_FACES_DIR', meson.project_source_root() / '..' / 'shared' / 'faces')
  gui_env.set('G_DEBUG', 'fatal-criticals')
  # Settings from the build's compiled schema, kept in memory: never the user's.
  gui_env.set('GSETTINGS_SCHEMA_DIR', meson.project_build_root() / 'data')
  gui_env.set('GSETTINGS_BACKEND', 'memory')
  # Projects: save and open through the chooser, broken and damaged files, autosave
  # recovery after a kill, export, Preferences, Simplified Chinese (the build's .mo).
  test('editor-project', python3,
    args: [files('test-project.py'), crease_exe,
           meson.project_build_root() / 'meson-logs' / 'gui-test-project',
           meson.project_build_root() / 'po'],
    env: gui_env, suite: 'gui', timeout: 400, is_parallel: false)
  test('editor', python3,
    args: [files('test-editor.py'), crease_exe,
           meson.project_build_root() / 'meson-logs' / 'gui-test'],
    env: gui_env, suite: 'gui', timeout: 300, is_parallel: false)
  # Suggest Regions, and Detect Landmarks when built with dlib (else its message).
  test('editor-detect', python3,
    args: [files('test-detect.py'), crease_exe,
           meson.project_build_root() / 'meson-logs' / 'gui-test-detect',
           have_detect ? 'detect' : 'nodetect'],
    env: gui_env, suite: 'gui', timeout: 400, is_parallel: false)
endif

# `meson test --benchmark`: crease --bench-responsiveness under Xvfb on the 136 -> 002 pair.
xvfb_run = find_program('xvfb-run', required: false)
if have_gui and xvfb_run.found()
  bench_env = environment()
  bench_env.set('CREASE_FACES_DIR', meson.project_source_root() / '..' / 'shared' / 'faces')
  bench_env.set('GSK_RENDERER', 'cairo')
  benchmark('responsiveness', xvfb_run,
    args: ['-a', '-s', '-screen 0 1400x900x24', crease_exe, '--bench-responsiveness'],
    env: bench_env, timeout: 300)
endif
