# src/core/document: the editable document, projects, autosave, the view transform.
core_sources += files(
  'crease-autosave.c',
  'crease-document-paint.c',
  'crease-document-project.c',
  'crease-document.c',
  'crease-project-images.c',
  'crease-project-save.c',
  'crease-project.c',
  'crease-project-sequence.c',
  'crease-view-transform.c',
  'crease-writer.c',
)
core_incs += include_directories('.')
