# tests/method: the unit tests of src/core/method.
unit_tests += {
  'dawf': {'src': files('test-dawf.c'), 'timeout': 120},
  'dawf-kept': {'src': files('test-dawf-kept.c')},
  'eri': {'src': files('test-eri.c')},
  'folds-same': {'src': files('test-folds-same.c'), 'timeout': 120},
  'heat': {'src': files('test-heat.c')},
  'metrics': {'src': files('test-metrics.c')},
  'regions': {'src': files('test-regions.c')},
  'rivals': {'src': files('test-rivals.c')},
}
