# src/core/mesh: triangulation, the elastic mesh, unfolding, warping.
core_sources += files(
  'crease-delaunay.c',
  'crease-lip-curve.c',
  'crease-lip-line.c',
  'crease-lip-ring.c',
  'crease-mesh-flip.c',
  'crease-mesh-place.c',
  'crease-mesh-unfold.c',
  'crease-mesh.c',
  'crease-segments.c',
  'crease-tent.c',
  'crease-warp.c',
)
core_incs += include_directories('.')
