/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Converting between the edited document and its .crease project. */
#include "config.h"

#include "crease-document-private.h"
#include "crease-document-project.h"

static gboolean
default_name (const char *name, int region)
{
  g_autofree char *def = g_strdup_printf ("Region %d", region);

  return name == NULL || g_strcmp0 (name, def) == 0;
}

CreaseProject *
crease_document_to_project (CreaseDocument *doc)
{
  CreaseProject *project;

  g_return_val_if_fail (CREASE_IS_DOCUMENT (doc), NULL);

  project = crease_project_new ();
  crease_project_set_inputs (project, crease_document_get_inputs (doc));
  if (!crease_labels_any (project->labels))
    g_clear_pointer (&project->labels, crease_labels_free);
  for (int role = 0; role < 3; role++)
    project->image_path[role] = g_strdup (crease_document_get_path (doc, role));
  for (int r = 1; r <= CREASE_PROJECT_MAX_NAMES && r <= CREASE_DOCUMENT_MAX_REGIONS; r++)
    {
      const char *name = crease_document_get_region_name (doc, r);

      project->region_name[r] = default_name (name, r) ? NULL : g_strdup (name);
    }
  return project;
}

void
crease_document_adopt_project (CreaseDocument *doc, const CreaseProject *project)
{
  g_return_if_fail (CREASE_IS_DOCUMENT (doc));
  g_return_if_fail (project != NULL);

  /* Set in place, not by the undoable setters: an opened project starts with an empty
   * history. */
  for (int role = 0; role < 3; role++)
    if (doc->inputs.image[role] != NULL)
      {
        g_free (doc->path[role]);
        doc->path[role] = g_strdup (project->image_path[role]);
      }
  for (int r = 1; r <= CREASE_PROJECT_MAX_NAMES && r <= CREASE_DOCUMENT_MAX_REGIONS; r++)
    if (!default_name (project->region_name[r], r))
      {
        g_free (doc->names[r]);
        doc->names[r] = g_strdup (project->region_name[r]);
      }
  crease_document_emit_changed (doc, CREASE_CHANGE_NAMES);
}

void
crease_document_load_project (CreaseDocument *doc, const CreaseProject *project,
                              const CreaseInputs *inputs)
{
  g_return_if_fail (CREASE_IS_DOCUMENT (doc));
  g_return_if_fail (project != NULL && inputs != NULL);

  crease_document_load (doc, inputs);
  crease_document_adopt_project (doc, project);
}

gboolean
crease_project_is_demo (const CreaseProject *project)
{
  g_return_val_if_fail (project != NULL, FALSE);
  return project->image_path[0] == NULL && project->image_path[1] == NULL
         && project->image_path[2] == NULL && project->sequence_path == NULL;
}
