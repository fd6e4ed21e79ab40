# tests/image: the unit tests of src/core/image.
unit_tests += {
  'formats': {'src': files('test-formats.c')},
  'image': {'src': files('test-image.c')},
  'jpeg-out': {'src': files('test-jpeg-out.c')},
  'photo': {'src': files('test-photo.c')},
  'plane': {'src': files('test-plane.c')},
  'png': {'src': files('test-png.c')},
}
