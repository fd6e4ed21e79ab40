# src/core/pipeline: the staged job, reduced previews, the report.
core_sources += files(
  'crease-animate.c',
  'crease-pipeline-checks.c',
  'crease-pipeline-folds.c',
  'crease-pipeline-labels.c',
  'crease-pipeline-outputs.c',
  'crease-pipeline-range.c',
  'crease-pipeline-regions.c',
  'crease-pipeline-refine.c',
  'crease-pipeline-repair.c',
  'crease-pipeline-rivals.c',
  'crease-pipeline-stages.c',
  'crease-pipeline-values.c',
  'crease-pipeline-warp.c',
  'crease-pipeline.c',
  'crease-reduce.c',
  'crease-report.c',
  'crease-sequence-run.c',
  'crease-sequence.c',
)
core_incs += include_directories('.')
