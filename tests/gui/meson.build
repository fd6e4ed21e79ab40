# The GUI test: the real editor under Xvfb, driven by xdotool (suite 'gui'). It runs
# crease-test-editor, the application of `crease` with a state file written from each
# window's properties and signals (CREASE_TEST_STATE); nothing of it is installed.
if have_gui
  test_editor = executable('crease-test-editor', 'crease-test-editor.c', 'crease-test-editor-widgets.c',
    dependencies: crease_app, include_directories: include_directories('../../src/app'),
    c_args: ['-DG_LOG_DOMAIN="Crease"'])
  python3 = find_program('python3')
  gui_env = environment()
  gui_env.set('CREASE_FACES_DIR', faces_dir)
  gui_env.set('G_DEBUG', 'fatal-criticals')
  # The GUI tests drag the drawn demo's landmarks: its faces, not the photo demo.
  gui_env.set('CREASE_DEMO', 'drawn')
  # Settings from the build's compiled schema, kept in memory: never the user's.
  gui_env.set('GSETTINGS_SCHEMA_DIR', meson.project_build_root() / 'data')
  gui_env.set('GSETTINGS_BACKEND', 'memory')
  # Projects: save and open through the chooser, broken and damaged files, autosave
  # recovery after a kill, export, Preferences, Simplified Chinese (the build's .mo).
  test('editor-project', python3,
    args: [files('test-project.py'), test_editor,
           meson.project_build_root() / 'meson-logs' / 'gui-test-project',
           meson.project_build_root() / 'po', crease_exe],
    env: gui_env, suite: 'gui', timeout: 400, is_parallel: false)
  test('editor', python3,
    args: [files('test-editor.py'), test_editor,
           meson.project_build_root() / 'meson-logs' / 'gui-test'],
    env: gui_env, suite: 'gui', timeout: 300, is_parallel: false)
  # The session: the start page (alone, no views under it), New project's photos each in the
  # role chosen for it, the swap button off the photo (a stroke where it was paints), the title in the header bar, New over a document,
  # Preferences under build-aux/run-demo (the build's own schema, none installed), the
  # message after undo and redo, the source photos given swapped, a project naming photos
  # outside its folder (the question, both answers), and the photo demo as `crease --demo`
  # opens it for a user (a current result, checked on a screenshot), the roles shown and
  # swapped with one click before any run; Ctrl+Z past the photos while a stroke's run
  # goes, whose result is then not shown as current; a project's photos named in the
  # views' titles; photos and a project dropped on the start page, a project on a view; a
  # crashed editor's copy offered in a window of its own beside photos opened; Ctrl+E with
  # no photos; Ctrl+N with a broken photo over unsaved changes, which keeps them.
  foreach case : ['start', 'new-roles', 'swap-off-photo', 'title', 'unsaved', 'run-demo', 'status', 'swap', 'outside',
                  'photo-demo', 'roles', 'undo-running', 'project-titles', 'start-drop',
                  'start-recent', 'view-drop', 'recovery-photos', 'export-empty', 'new-broken']
    test('editor-' + case, python3,
      args: [files('test-session.py'), case, test_editor,
             meson.project_build_root() / 'meson-logs' / 'gui-test-' + case],
      env: gui_env, suite: 'gui', timeout: 300, is_parallel: false)
  endforeach
  # The views and the keyboard: Ctrl+Tab and the framed view, the keys back to the views
  # after a λ, the Keyboard Shortcuts window's size, the keyboard brush, the result view
  # enlarged and restored by its button; the wheel over the side panel, which scrolls it; a
  # region renamed, named so at once in the region table; Ctrl+Z after d0 set with Enter; the
  # d0 field emptied; the range warning naming a renamed region.
  foreach case : ['next-view', 'lambda-focus', 'shortcuts', 'brush-keys', 'enlarge', 'panel-wheel',
                  'region-name', 'd0-undo', 'd0-emptied', 'warning-name']
    test('editor-' + case, python3,
      args: [files('test-views.py'), case, test_editor,
             meson.project_build_root() / 'meson-logs' / 'gui-test-' + case],
      env: gui_env, suite: 'gui', timeout: 300, is_parallel: false)
  endforeach
  # The Geometry drop-down in Simplified Chinese (the build's .mo).
  test('editor-zh-geometry', python3,
    args: [files('test-views.py'), 'zh-geometry', test_editor,
           meson.project_build_root() / 'meson-logs' / 'gui-test-zh-geometry',
           meson.project_build_root() / 'po'],
    env: gui_env, suite: 'gui', timeout: 300, is_parallel: false)
  # What the editor says: the placement prompt during a detection (with dlib), the time
  # "after the edit" of a slow eraser stroke and of a slow landmark drag; nothing covering
  # anything (the fold hint, the zoom level, the message bar, the titles, Diff's colour bar);
  # a sound photo opened without the broken .pts beside it, and what to do; the repairs
  # said with the exact result after a refused preview; a long file name in a view's title.
  foreach case : (have_detect ? ['detect-prompt'] : []) + ['lag', 'lag-drag', 'overlaps',
                                                           'bad-pts', 'repair-message', 'long-title']
    test('editor-' + case, python3,
      args: [files('test-status.py'), case, test_editor,
             meson.project_build_root() / 'meson-logs' / 'gui-test-' + case],
      env: gui_env, suite: 'gui', timeout: 300, is_parallel: false)
  endforeach
  # Any two of the four methods compared: VTC and MD picked in the Compare drop-downs,
  # Split, Flip and Diff on screen, the CorD table with all four.
  test('editor-compare', python3,
    args: [files('test-compare.py'), test_editor,
           meson.project_build_root() / 'meson-logs' / 'gui-test-compare'],
    env: gui_env, suite: 'gui', timeout: 300, is_parallel: false)
  # The result view under GTK's GL renderer (Mesa's llvmpipe under Xvfb), the default of
  # most users: its tile textures as cairo draws them, no seam, at the fit, zoomed, flipped.
  test('editor-gl', python3,
    args: [files('test-gl.py'), test_editor,
           meson.project_build_root() / 'meson-logs' / 'gui-test-gl'],
    env: gui_env, suite: 'gui', timeout: 300, is_parallel: false)
  # The dip's mark in region 1's λ field ("0.98 ↓"), its tooltip, none on a region not
  # lowered, none once λ 1 is ticked (doc/algorithm.md §5).
  test('editor-lowered', python3,
    args: [files('test-lowered.py'), test_editor,
           meson.project_build_root() / 'meson-logs' / 'gui-test-lowered'],
    env: gui_env, suite: 'gui', timeout: 300, is_parallel: false)
  # The Geometry drop-down: Tent picked with a click and keys runs again with other
  # landmarks, no fold, a changed result; Ctrl+Z brings DaWF's geometry back.
  test('editor-geometry', python3,
    args: [files('test-geometry.py'), test_editor,
           meson.project_build_root() / 'meson-logs' / 'gui-test-geometry'],
    env: gui_env, suite: 'gui', timeout: 300, is_parallel: false)
  # A target landmark dragged into a fold: the repaired preview at once and after
  # release, the amber marks, Apply Repairs and its undo (doc/algorithm.md §3, §9).
  test('editor-fold', python3,
    args: [files('test-fold.py'), test_editor,
           meson.project_build_root() / 'meson-logs' / 'gui-test-fold'],
    env: gui_env, suite: 'gui', timeout: 300, is_parallel: false)
  # The timeline played and paused, a WebM exported through Export Animation and a long
  # export stopped (no file, no temporary): only with the encoders (-Danimate).
  if have_animate
    test('editor-timeline', python3,
      args: [files('test-timeline.py'), test_editor,
             meson.project_build_root() / 'meson-logs' / 'gui-test-timeline'],
      env: gui_env, suite: 'gui', timeout: 400, is_parallel: false)
  endif
  # The result view at 100 %: a landmark drag and a brush stroke of 136 -> 002 shown while
  # the button is still held, at full resolution (the fine pattern of the exact result).
  test('editor-live-full-size', python3,
    args: [files('test-live.py'), 'full-size', test_editor,
           meson.project_build_root() / 'meson-logs' / 'gui-test-live-full-size'],
    env: gui_env, suite: 'gui', timeout: 300, is_parallel: false)
  # Flip pressed right after a drag's release: the other method on screen, its textures
  # made ahead while the worker was idle.
  test('editor-flip-after-release', python3,
    args: [files('test-live.py'), 'flip-after-release', test_editor,
           meson.project_build_root() / 'meson-logs' / 'gui-test-flip-after-release'],
    env: gui_env, suite: 'gui', timeout: 300, is_parallel: false)
  # A source sequence opened through Open Sequence… and its chooser, its key frame set,
  # the timeline scrubbed over its frames (the source view and the result follow), the
  # project saved and opened again with it: with the decoder (-Danimate) and dlib.
  if have_animate and have_detect
    test('editor-sequence', python3,
      args: [files('test-sequence.py'), test_editor,
             meson.project_build_root() / 'meson-logs' / 'gui-test-sequence', crease_cli],
      env: gui_env, suite: 'gui', timeout: 900, is_parallel: false)
  endif
  # Suggest Regions, and Detect Landmarks when built with dlib (else its message).
  test('editor-detect', python3,
    args: [files('test-detect.py'), test_editor,
           meson.project_build_root() / 'meson-logs' / 'gui-test-detect',
           have_detect ? 'detect' : 'nodetect'],
    env: gui_env, suite: 'gui', timeout: 400, is_parallel: false)
endif

# `meson test --benchmark`: the editor under Xvfb on the 136 -> 002 pair, at its size and
# padded into a 4000x3000 frame: a landmark drag, a brush and an eraser stroke and d0
# changes timed to the results on screen, beside bench case (c) in the same run.
xvfb_run = find_program('xvfb-run', required: false)
if have_gui
  bench_responsiveness = executable('crease-bench-responsiveness',
    'crease-bench-responsiveness.c', 'crease-bench-responsiveness-report.c',
    'crease-bench-responsiveness-write.c',
    '../../src/cli/crease-bench-frames.c',
    dependencies: [crease_app, json],
    include_directories: include_directories('../../src/app', '../../src/cli'),
    c_args: ['-DG_LOG_DOMAIN="Crease"'])
endif
if have_gui and xvfb_run.found()
  bench_env = environment()
  bench_env.set('CREASE_FACES_DIR', faces_dir)
  bench_env.set('CREASE_CLI', crease_cli.full_path())
  bench_env.set('GSK_RENDERER', 'cairo')
  # Settings on defaults, in memory; its autosave in the build, never the user's cache.
  bench_env.set('GSETTINGS_SCHEMA_DIR', meson.project_build_root() / 'data')
  bench_env.set('GSETTINGS_BACKEND', 'memory')
  bench_env.set('XDG_CACHE_HOME', meson.project_build_root() / 'meson-logs' / 'bench-cache')
  benchmark('responsiveness', xvfb_run,
    args: ['-a', '-s', '-noreset -screen 0 1400x900x24', bench_responsiveness],
    env: bench_env, depends: [crease_cli], timeout: 1200)
endif
# The side panel's λ field while the dip's mark is in its text: only a number and the mark
# can be typed, and its value is the number (a GTK widget: under Xvfb, no editor).
if have_gui
  lambda_text_test = executable('test-lambda-text', 'test-lambda-text.c',
    dependencies: crease_app, include_directories: include_directories('../../src/app'),
    c_args: ['-DG_LOG_DOMAIN="Crease"'])
endif
if have_gui and xvfb_run.found()
  test('editor-lambda-text', xvfb_run, args: ['-a', lambda_text_test],
    env: gui_env, suite: 'gui', timeout: 60, is_parallel: false)
endif
