# src/core/image: planar images, photo decoding and checks, PNG writing, region maps.
core_sources += files(
  'crease-image-check.c',
  'crease-image-compact.c',
  'crease-image-format.c',
  'crease-image-jpeg.c',
  'crease-image-load.c',
  'crease-image.c',
  'crease-jpeg-out.c',
  'crease-labels-log.c',
  'crease-labels.c',
  'crease-plane.c',
  'crease-png.c',
)
core_incs += include_directories('.')
