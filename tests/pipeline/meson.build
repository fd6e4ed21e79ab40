# tests/pipeline: the unit tests of src/core/pipeline.
unit_tests += {
  'animate': {'src': files('test-animate.c'), 'timeout': 300},
  'compose-changed': {'src': files('test-compose-changed.c'), 'timeout': 300},
  'edge': {'src': files('test-edge.c'), 'timeout': 300},
  'folds': {'src': [files('test-folds.c'), folds_probe], 'timeout': 300},
  'geometry': {'src': files('test-geometry.c'), 'timeout': 300},
  'live': {'src': files('test-live.c', 'test-live-kept.c', 'test-live-idle.c'), 'timeout': 300},
  'intensity': {'src': files('test-intensity.c'), 'timeout': 300},
  'inputs': {'src': files('test-inputs.c', '../face/facebox-util.c'), 'timeout': 120},
  'lips': {'src': files('test-lips.c'), 'timeout': 120},
  'pipeline': {'src': files('test-pipeline.c'), 'timeout': 120},
  'range': {'src': files('test-range.c'), 'timeout': 120},
  'reduce': {'src': files('test-reduce.c')},
  'report': {'src': files('test-report.c')},
  'sequence': {'src': files('test-sequence.c')},
}
