# src/core/method: the wrinkle mapping methods (DaWF, ERI, VTC, MD), regions, solvers, CorD, heat maps.
core_sources += files(
  'crease-dawf.c',
  'crease-dawf-components.c',
  'crease-dawf-reuse.c',
  'crease-dawf-idle.c',
  'crease-eri.c',
  'crease-folds.c',
  'crease-heat.c',
  'crease-md.c',
  'crease-metrics.c',
  'crease-multigrid.c',
  'crease-range.c',
  'crease-regions.c',
  'crease-skin.c',
  'crease-vtc.c',
)
core_incs += include_directories('.')
