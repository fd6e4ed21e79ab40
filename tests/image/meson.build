# tests/image: the unit tests of src/core/image.
unit_tests += {
  'formats': {'src': files('test-formats.c')},
  'image': {'src': files('test-image.c')},
  'labels-log': {'src': files('test-labels-log.c')},
  'jpeg-out': {'src': files('test-jpeg-out.c')},
  'photo': {'src': files('test-photo.c')},
  'plane': {'src': files('test-plane.c')},
  'png': {'src': files('test-png.c')},
  'rgb': {'src': files('test-rgb.c')},
}
