test_env = environment()
test_env.set('G_TEST_SRCDIR', meson.current_source_dir())
test_env.set('G_TEST_BUILDDIR', meson.current_build_dir())
# The real photos: only the repository's own (tests/data/faces/README.md). A test whose
# fixture is missing fails; it never skips.
faces_dir = meson.current_source_dir() / 'data' / 'faces'
test_env.set('CREASE_FACES_DIR', faces_dir)
test_env.set('G_DEBUG', 'fatal-criticals')
# Under ThreadSanitizer (tests/tsan.supp): GSlice's magazines pass memory between threads
# inside libglib, unseen, so it allocates with malloc; OpenBLAS's threads wait on flags of
# their own, unseen, and neither a suppression nor libignore can cover its kernels (a
# second executable segment), so it runs on the calling thread.
if get_option('b_sanitize').contains('thread')
  test_env.set('G_SLICE', 'always-malloc')
  test_env.set('OPENBLAS_NUM_THREADS', '1')
endif

# One folder per domain of src/core, each listing its unit tests (name: options); the
# executables are built here, as build/tests/test-NAME.
test_inc = include_directories('.')
test_util = files('test-util.c')
fold_pair = files('fold-pair.c')
folds_probe = files('folds-probe.c')
probe_time = files('tools/probe-time.c')
unit_tests = {
  # Hostile input crosses every domain: the limits on each kind of input.
  'hostile': {'src': files('test-hostile.c'), 'timeout': 120},
}
foreach domain : ['base', 'image', 'face', 'mesh', 'method', 'refine', 'pipeline',
                  'document', 'demo']
  subdir(domain)
endforeach

foreach name, opts : unit_tests
  exe = executable('test-' + name, opts['src'], test_util,
    dependencies: crease_core, include_directories: test_inc,
    c_args: ['-DG_LOG_DOMAIN="Crease"'])
  test(name, exe, env: test_env, suite: 'unit', timeout: opts.get('timeout', 60),
    protocol: 'tap', args: ['--tap'])
endforeach

# The editor's export (cairo + pango, no display): links the editor's library.
if have_gui
  export_test = executable('test-export', 'app/test-export.c', test_util,
    dependencies: crease_app,
    include_directories: [test_inc, include_directories('../src/app')],
    c_args: ['-DG_LOG_DOMAIN="Crease"'])
  test('export', export_test, env: test_env, suite: 'unit', protocol: 'tap', args: ['--tap'])
  # The pipeline's worker thread (a GTK type: its replies carry GdkTextures).
  worker_test = executable('test-worker', 'app/test-worker.c', test_util,
    dependencies: crease_app,
    include_directories: [test_inc, include_directories('../src/app')],
    c_args: ['-DG_LOG_DOMAIN="Crease"'])
  test('worker', worker_test, env: test_env, suite: 'unit', timeout: 120,
    protocol: 'tap', args: ['--tap'])
  # The result views' tile textures (GdkTextures, no display).
  tiles_test = executable('test-tiles', 'app/test-tiles.c', test_util,
    dependencies: crease_app,
    include_directories: [test_inc, include_directories('../src/app')],
    c_args: ['-DG_LOG_DOMAIN="Crease"'])
  test('tiles', tiles_test, env: test_env, suite: 'unit', protocol: 'tap', args: ['--tap'])
  # Not a test: a landmark drag's previews through the editor's worker (tests/tools/worker-probe.c).
  executable('worker-probe', 'tools/worker-probe.c', probe_time, test_util,
    dependencies: crease_app,
    include_directories: [test_inc, include_directories('../src/app')],
    c_args: ['-DG_LOG_DOMAIN="Crease"'])
endif

# Automatic landmarks: only with dlib; reads tests/data/faces and the dlib model.
if have_detect
  detect_test = executable('test-detect', 'detect/test-detect.c', test_util,
    dependencies: [crease_core, crease_detect], include_directories: test_inc,
    c_args: ['-DG_LOG_DOMAIN="Crease"'])
  test('detect', detect_test, env: test_env, suite: 'unit', timeout: 180,
    protocol: 'tap', args: ['--tap'])
endif

# End to end through the real crease-cli binary: cli (synth, detect, suggest, projects) and
# cli-hostile (refusals; with the build's catalogues, its Simplified Chinese messages),
# cli-jpeg (a JPEG result made from the target's own file), cli-outputs (outputs checked
# first, kept whole through failures and signals).
cli_env = test_env
cli_env.set('CREASE_CLI', crease_cli.full_path())
foreach name : ['cli', 'cli-hostile', 'cli-jpeg', 'cli-outputs']
  cli_test = executable('test-' + name, 'cli/test-' + name + '.c', 'cli/cli-util.c',
    'cli/cli-fixture.c', test_util, dependencies: crease_core, include_directories: test_inc,
    c_args: ['-DG_LOG_DOMAIN="Crease"'])
  test(name, cli_test, env: cli_env, suite: 'cli', timeout: 180,
    depends: [crease_cli, po_targets[0]],
    protocol: 'tap', args: ['--tap'])
endforeach
cli_rivals_test = executable('test-cli-rivals', 'cli/test-cli-rivals.c', test_util,
  dependencies: crease_core, include_directories: test_inc,
  c_args: ['-DG_LOG_DOMAIN="Crease"'])
test('cli-rivals', cli_rivals_test, env: cli_env, suite: 'cli', timeout: 240,
  depends: [crease_cli], protocol: 'tap', args: ['--tap'])
# animate's encoders round-trip through libavformat: only with them (-Danimate).
if have_animate
  cli_animate_test = executable('test-cli-animate', 'cli/test-cli-animate.c', 'cli/cli-util.c',
    test_util, dependencies: [crease_core] + animate_deps, include_directories: test_inc,
    c_args: ['-DG_LOG_DOMAIN="Crease"'])
  test('cli-animate', cli_animate_test, env: cli_env, suite: 'cli', timeout: 300,
    depends: [crease_cli], protocol: 'tap', args: ['--tap'])
endif
# src/media's video reader: only with FFmpeg.
if have_animate
  decode_test = executable('test-decode', 'media/test-decode.c', test_util,
    dependencies: [crease_core, crease_media], include_directories: test_inc,
    c_args: ['-DG_LOG_DOMAIN="Crease"'])
  test('decode', decode_test, env: test_env, suite: 'unit', protocol: 'tap', args: ['--tap'])
endif
# crease-cli sequence: the frames' landmarks need dlib, the WebM read back FFmpeg.
if have_animate and have_detect
  cli_sequence_test = executable('test-cli-sequence', 'cli/test-cli-sequence.c', 'cli/cli-util.c',
    test_util, dependencies: [crease_core], include_directories: test_inc,
    c_args: ['-DG_LOG_DOMAIN="Crease"'])
  test('cli-sequence', cli_sequence_test, env: cli_env, suite: 'cli', timeout: 600,
    depends: [crease_cli], protocol: 'tap', args: ['--tap'])
endif
subdir('gui')
subdir('fuzz')

# The folder rule of doc/architecture.md: no include from a lower folder to a higher one.
test('architecture', find_program('python3'),
  args: [files('test-architecture.py'), meson.project_source_root()],
  suite: 'architecture', protocol: 'tap')

# What `meson install` puts down holds no path of this tree and none of the test machinery.
test('install-clean', find_program('../build-aux/check-install'),
  args: [meson.project_source_root(), meson.project_build_root()],
  suite: 'install', timeout: 120, is_parallel: false)

# Not a test: prints the skin-detail figures of any photo set (tests/tools/skin-figures.c).
executable('skin-figures', 'tools/skin-figures.c', fold_pair, dependencies: crease_core,
  include_directories: test_inc,
  c_args: ['-DG_LOG_DOMAIN="Crease"'])
# Not a test: how far one landmark's drag reaches through the pipeline (tests/tools/drag-reach.c).
executable('drag-reach', 'tools/drag-reach.c', test_util, dependencies: crease_core,
  include_directories: test_inc,
  c_args: ['-DG_LOG_DOMAIN="Crease"'])
# Not a test: a mesh model with the face's outline as a seam, probed (tests/tools/mesh-seam.c).
executable('mesh-seam', 'tools/mesh-seam.c', test_util, dependencies: crease_core,
  include_directories: test_inc,
  c_args: ['-DG_LOG_DOMAIN="Crease"'])
# Not a test: a landmark drag's previews timed stage by stage (tests/tools/drag-probe.c).
executable('drag-probe', 'tools/drag-probe.c', probe_time, test_util, dependencies: crease_core,
  include_directories: test_inc,
  c_args: ['-DG_LOG_DOMAIN="Crease"'])
# Not a test: the DaWF solver's build and solve timed, direct and multigrid.
executable('solve-probe', 'tools/solve-probe.c', dependencies: crease_core,
  include_directories: [test_inc, include_directories('../src/core/method')],
  c_args: ['-DG_LOG_DOMAIN="Crease"'])
# Not a test: the folds probe on other sources and filter parameters (tests/tools/folds-lab.c).
executable('folds-lab', 'tools/folds-lab.c', folds_probe, test_util, dependencies: crease_core,
  include_directories: test_inc,
  c_args: ['-DG_LOG_DOMAIN="Crease"'])
# Not a test: a built-in demo saved as files and a project (tests/tools/demo-save.c).
executable('demo-save', 'tools/demo-save.c', dependencies: crease_core,
  include_directories: test_inc,
  c_args: ['-DG_LOG_DOMAIN="Crease"'])
