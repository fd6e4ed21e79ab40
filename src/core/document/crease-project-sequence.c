/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The project file's "sequence" member: a source sequence as the source pair. */
#include "config.h"

#include <glib/gi18n-lib.h>
#include <glib/gstdio.h>

#include <math.h>
#include <stdarg.h>

#include "crease-error.h"
#include "crease-project-private.h"
#include "crease-sequence.h"

static void problem (GPtrArray *problems, const char *path, CreaseErrorCode code,
                     const char *format, ...) G_GNUC_PRINTF (4, 5);

static void
problem (GPtrArray *problems, const char *path, CreaseErrorCode code, const char *format, ...)
{
  g_autofree char *what = NULL;
  va_list args;

  if (problems == NULL)
    return;
  va_start (args, format);
  what = g_strdup_vprintf (format, args);
  va_end (args);
  g_ptr_array_add (problems, g_error_new (CREASE_ERROR, code, _("“%s”: %s"), path, what));
}

/* Frame @name of @obj, a whole number from 1, into @index (from 0); FALSE when it is
 * missing or not one. */
static gboolean
read_frame (JsonObject *obj, const char *name, int *index)
{
  JsonNode *node = json_object_get_member (obj, name);
  double v;

  if (node == NULL || !JSON_NODE_HOLDS_VALUE (node))
    return FALSE;
  if (json_node_get_value_type (node) == G_TYPE_INT64)
    v = (double) json_node_get_int (node);
  else if (json_node_get_value_type (node) == G_TYPE_DOUBLE)
    v = json_node_get_double (node);
  else
    return FALSE;
  if (!isfinite (v) || v != floor (v) || v < 1 || v > CREASE_SEQUENCE_MAX_FRAMES)
    return FALSE;
  *index = (int) v - 1;
  return TRUE;
}

/* The path member, canonical, or NULL with a problem. */
static char *
read_path (JsonObject *obj, const char *path, const char *dir, GPtrArray *problems)
{
  JsonNode *node = json_object_get_member (obj, "path");
  g_autofree char *name = NULL;

  if (node == NULL || !JSON_NODE_HOLDS_VALUE (node)
      || json_node_get_value_type (node) != G_TYPE_STRING || !*json_node_get_string (node))
    {
      problem (problems, path, CREASE_ERROR_FORMAT, _("the source sequence has no “path” "
               "naming its folder of frames or video; it is left out"));
      return NULL;
    }
  name = g_filename_from_utf8 (json_node_get_string (node), -1, NULL, NULL, NULL);
  if (name == NULL)
    {
      problem (problems, path, CREASE_ERROR_FORMAT, _("the file name of the source sequence "
               "cannot be used here; it is left out"));
      return NULL;
    }
  return crease_project_canonical (name, dir);
}

void
crease_project_read_sequence (JsonObject *root, const char *path, const char *dir,
                              CreaseProject *project, GPtrArray *problems)
{
  JsonNode *node = json_object_get_member (root, "sequence");
  JsonObject *obj;
  static const char *const names[2] = { "neutral_frame", "key_frame" };
  int *index[2] = { &project->sequence_neutral, &project->sequence_key };

  if (node == NULL || JSON_NODE_HOLDS_NULL (node))
    return;
  if (!JSON_NODE_HOLDS_OBJECT (node))
    {
      problem (problems, path, CREASE_ERROR_FORMAT,
               _("“sequence” is not an object; the source sequence is left out"));
      return;
    }
  obj = json_node_get_object (node);
  project->sequence_path = read_path (obj, path, dir, problems);
  if (project->sequence_path == NULL)
    return;
  project->sequence_outside = !crease_project_in_folder (project->sequence_path, dir);
  if (!g_file_test (project->sequence_path, G_FILE_TEST_EXISTS))
    problem (problems, path, CREASE_ERROR_IO, _("the source sequence is no longer at “%s”: "
             "it may have been moved or renamed; open it again"), project->sequence_path);
  for (int k = 0; k < 2; k++)
    if (!read_frame (obj, names[k], index[k]))
      {
        *index[k] = 0;
        problem (problems, path, CREASE_ERROR_FORMAT, _("the sequence's “%s” is missing or "
                 "not a whole number from 1 to %d; frame 1 is used"), names[k],
                 CREASE_SEQUENCE_MAX_FRAMES);
      }
}

gboolean
crease_project_add_sequence (JsonBuilder *b, const CreaseProject *project, const char *dir,
                             GError **error)
{
  g_autofree char *abs = NULL, *rel = NULL, *utf8 = NULL;

  if (project->sequence_path == NULL)
    return TRUE;
  abs = crease_project_canonical (project->sequence_path, NULL);
  rel = crease_project_relative_path (abs, dir);
  utf8 = g_filename_to_utf8 (rel, -1, NULL, NULL, NULL);
  if (utf8 == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   _("The file name of the source sequence cannot be stored in a project: "
                   "rename “%s” to a name in UTF-8"), abs);
      return FALSE;
    }
  json_builder_set_member_name (b, "sequence");
  json_builder_begin_object (b);
  json_builder_set_member_name (b, "path");
  json_builder_add_string_value (b, utf8);
  json_builder_set_member_name (b, "neutral_frame");
  json_builder_add_int_value (b, project->sequence_neutral + 1);
  json_builder_set_member_name (b, "key_frame");
  json_builder_add_int_value (b, project->sequence_key + 1);
  json_builder_end_object (b);
  return TRUE;
}
