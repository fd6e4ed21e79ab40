# tests/document: the unit tests of src/core/document.
unit_tests += {
  'autosave': {'src': files('test-autosave.c')},
  'document': {'src': files('test-document.c')},
  'project': {'src': files('test-project.c', 'project-util.c')},
  'project-broken': {'src': files('test-project-broken.c', 'project-util.c')},
  'view-transform': {'src': files('test-view-transform.c')},
  'writer': {'src': files('test-writer.c')},
}
