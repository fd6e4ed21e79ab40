test_env = environment()
test_env.set('G_TEST_SRCDIR', meson.current_source_dir())
test_env.set('G_TEST_BUILDDIR', meson.current_build_dir())
# The real photos: only the repository's own (tests/data/faces/README.md). A test whose
# fixture is missing fails; it never skips.
faces_dir = meson.current_source_dir() / 'data' / 'faces'
test_env.set('CREASE_FACES_DIR', faces_dir)
test_env.set('G_DEBUG', 'fatal-criticals')

unit_tests = {
  'image': {}, 'png': {},
  'landmarks': {},
  'transfer': {},
  'mesh': {},
  'warp': {},
  'regions': {},
  'dawf': {'timeout': 120},
  'eri': {},
  'metrics': {},
  'pipeline': {'timeout': 120},
  'report': {}, 'json': {}, 'heat': {}, 'reduce': {},
  'demo': {},
  'project': {},
  'view-transform': {}, 'document': {},
  'suggest': {'timeout': 120},
  'autosave': {},
  'hostile': {'timeout': 120},
  'repair': {'timeout': 120},
  'quality': {'timeout': 300},
  'flow': {'timeout': 120},
  'facebox': {'timeout': 120},
  'edge': {'timeout': 300},
  'photo': {},
}

foreach name, opts : unit_tests
  exe = executable('test-' + name, 'test-' + name + '.c', 'test-util.c',
    dependencies: crease_core,
    c_args: ['-DG_LOG_DOMAIN="Crease"'])
  test(name, exe, env: test_env, suite: 'unit', timeout: opts.get('timeout', 60),
    protocol: 'tap', args: ['--tap'])
endforeach

# The editor's export (cairo + pango, no display): links the editor's library.
if have_gui
  export_test = executable('test-export', 'test-export.c', 'test-util.c',
    dependencies: crease_app, include_directories: include_directories('../src/app'),
    c_args: ['-DG_LOG_DOMAIN="Crease"'])
  test('export', export_test, env: test_env, suite: 'unit', protocol: 'tap', args: ['--tap'])
endif

# Automatic landmarks: only with dlib; reads tests/data/faces and the dlib model.
if have_detect
  detect_test = executable('test-detect', 'test-detect.c', 'test-util.c',
    dependencies: [crease_core, crease_detect],
    c_args: ['-DG_LOG_DOMAIN="Crease"'])
  test('detect', detect_test, env: test_env, suite: 'unit', timeout: 180,
    protocol: 'tap', args: ['--tap'])
endif

# End to end through the real crease-cli binary.
cli_test = executable('test-cli', 'test-cli.c', 'test-util.c',
  dependencies: crease_core,
  c_args: ['-DG_LOG_DOMAIN="Crease"'])
cli_env = test_env
cli_env.set('CREASE_CLI', crease_cli.full_path())
# With the build's catalogues: its Simplified Chinese messages are tested.
test('cli', cli_test, env: cli_env, suite: 'cli', timeout: 180,
  depends: [crease_cli, po_targets[0]],
  protocol: 'tap', args: ['--tap'])
subdir('gui')
subdir('fuzz')

# What `meson install` puts down holds no path of this tree and none of the test machinery.
test('install-clean', find_program('../build-aux/check-install'),
  args: [meson.project_source_root(), meson.project_build_root()],
  suite: 'install', timeout: 120, is_parallel: false)

# Not a test: prints the skin-detail figures of any photo set (tests/tools/skin-figures.c).
executable('skin-figures', 'tools/skin-figures.c', dependencies: crease_core,
  c_args: ['-DG_LOG_DOMAIN="Crease"'])
