# tests/mesh: the unit tests of src/core/mesh.
unit_tests += {
  'closed-mouth': {'src': files('test-closed-mouth.c')},
  'flip': {'src': files('test-flip.c')},
  'lip-line': {'src': files('test-lip-line.c')},
  'mesh': {'src': files('test-mesh.c')},
  'tent': {'src': files('test-tent.c')},
  'warp': {'src': files('test-warp.c')},
}
