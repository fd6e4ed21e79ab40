if have_gui
  app_sources = files(
    'crease-animation-dialog.c',
    'crease-animation-job.c',
    'crease-application.c',
    'crease-brush-tool.c',
    'crease-canvas.c',
    'crease-detect-job.c',
    'crease-export.c',
    'crease-landmark-tool.c',
    'crease-message-bar.c',
    'crease-palette.c',
    'crease-preferences-dialog.c',
    'crease-result-view.c',
    'crease-sequence-job.c',
    'crease-side-panel.c',
    'crease-side-panel-result.c',
    'crease-tiles.c',
    'crease-timeline.c',
    'crease-window.c',
    'crease-window-animation.c',
    'crease-window-checks.c',
    'crease-window-detect.c',
    'crease-window-open.c',
    'crease-window-outside.c',
    'crease-window-project.c',
    'crease-window-recent.c',
    'crease-window-save.c',
    'crease-window-export.c',
    'crease-window-repair.c',
    'crease-window-sequence.c',
    'crease-window-regions.c',
    'crease-window-views.c',
    'crease-worker.c',
    'crease-worker-textures.c',
  )
  # Automatic landmarks when built with dlib; the editor says how to get them otherwise.
  app_deps = [crease_core, crease_media, gtk]
  if have_detect
    app_deps += crease_detect
  endif
  libcrease_app = static_library('crease-app', app_sources, crease_resources[1],
    dependencies: app_deps,
    c_args: ['-DG_LOG_DOMAIN="Crease"'])
  # The resource bundle is linked into each executable: from a static library its
  # constructor would be dropped, nothing referencing it.
  crease_app = declare_dependency(link_with: libcrease_app, sources: crease_resources,
    dependencies: app_deps)
  crease_exe = executable('crease', 'main.c',
    dependencies: crease_app,
    c_args: ['-DG_LOG_DOMAIN="Crease"'],
    install: true)
endif
