# src/core/face: landmarks, their repair, the mean shape, eq. 1 transfer, face boxes.
core_sources += files(
  'crease-facebox.c',
  'crease-landmarks.c',
  'crease-lip-refine.c',
  'crease-mean-shape.c',
  'crease-repair.c',
  'crease-track.c',
  'crease-transfer.c',
)
core_incs += include_directories('.')
