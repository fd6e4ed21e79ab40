core_sources = files(
  'crease-error.c', 'crease-locale.c',
  'crease-parallel.c',
  'crease-image.c', 'crease-image-check.c', 'crease-image-compact.c', 'crease-image-jpeg.c', 'crease-facebox.c',
  'crease-labels.c', 'crease-png.c',
  'crease-file.c', 'crease-outputs.c',
  'crease-landmarks.c', 'crease-repair.c',
  'crease-mean-shape.c',
  'crease-transfer.c',
  'crease-mesh.c', 'crease-mesh-place.c', 'crease-mesh-unfold.c',
  'crease-delaunay.c',
  'crease-warp.c',
  'crease-regions.c',
  'crease-dawf.c',
  'crease-multigrid.c',
  'crease-eri.c',
  'crease-metrics.c',
  'crease-pipeline.c',
  'crease-pipeline-outputs.c',
  'crease-pipeline-values.c', 'crease-pipeline-repair.c',
  'crease-pipeline-refine.c',
  'crease-flow.c',
  'crease-mouth.c',
  'crease-quality.c',
  'crease-report.c', 'crease-json.c',
  'crease-reduce.c', 'crease-heat.c',
  'crease-demo.c', 'crease-demo-render.c',
  'crease-project.c',
  'crease-project-save.c',
  'crease-suggest.c',
  'crease-suggest-align.c',
  'crease-view-transform.c', 'crease-document.c', 'crease-document-paint.c',
  'crease-autosave.c', 'crease-document-project.c',
)

core_deps = [glib, gio, gobject, pixbuf, jpeg, json, libpng, zlib, cholmod, libm, threads]

libcrease_core = static_library('crease-core', core_sources,
  dependencies: core_deps,
  include_directories: config_inc,
  c_args: ['-DG_LOG_DOMAIN="Crease"'])

crease_core = declare_dependency(
  link_with: libcrease_core,
  dependencies: core_deps,
  include_directories: [include_directories('.'), config_inc])
