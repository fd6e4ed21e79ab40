# tests/face: the unit tests of src/core/face.
unit_tests += {
  'facebox': {'src': files('test-facebox.c', 'facebox-util.c'), 'timeout': 120},
  'hand': {'src': files('test-hand.c', 'repair-util.c'), 'timeout': 120},
  'landmarks': {'src': files('test-landmarks.c')},
  'lip-refine': {'src': files('test-lip-refine.c')},
  'repair': {'src': files('test-repair.c', 'repair-util.c'), 'timeout': 120},
  'repair-frames': {'src': files('test-repair-frames.c', 'repair-util.c'), 'timeout': 120},
  'track': {'src': files('test-track.c')},
  'transfer': {'src': files('test-transfer.c')},
}
