/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The .crease project file: writing it with JsonBuilder, atomically. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <string.h>

#include <gdk-pixbuf/gdk-pixbuf.h>
#include <json-glib/json-glib.h>

#include "crease-error.h"
#include "crease-file.h"
#include "crease-json.h"
#include "crease-project.h"
#include "crease-project-private.h"


static gboolean
landmarks_finite (const CreaseLandmarks *landmarks)
{
  for (int k = 0; k < landmarks->n; k++)
    if (!isfinite (landmarks->points[k].x) || !isfinite (landmarks->points[k].y))
      return FALSE;
  return TRUE;
}

/* The path of @file relative to directory @dir, both absolute and canonical. */
char *
crease_project_relative_path (const char *file, const char *dir)
{
  g_auto (GStrv) f = g_strsplit (file, "/", -1);
  g_auto (GStrv) d = g_strsplit (dir, "/", -1);
  GString *out = g_string_new (NULL);
  int i = 0, nd = g_strv_length (d);

  /* canonical paths have no empty components but the leading one (and "/" itself) */
  if (nd > 0 && d[nd - 1][0] == '\0')
    nd--;
  while (i < nd && f[i] != NULL && f[i + 1] != NULL && strcmp (f[i], d[i]) == 0)
    i++;
  for (int k = i; k < nd; k++)
    g_string_append (out, "../");
  for (int k = i; f[k] != NULL; k++)
    {
      g_string_append (out, f[k]);
      if (f[k + 1] != NULL)
        g_string_append_c (out, '/');
    }
  return g_string_free (out, FALSE);
}

static char *
labels_to_base64 (const CreaseLabels *labels, GError **error)
{
  g_autoptr (GByteArray) png = crease_labels_encode_png (labels, error);

  if (png == NULL)
    return NULL;
  return g_base64_encode (png->data, png->len);
}

static gboolean
add_images (JsonBuilder *b, const CreaseProject *project, const char *dir, GError **error)
{
  json_builder_set_member_name (b, "images");
  json_builder_begin_object (b);
  for (int role = 0; role < 3; role++)
    {
      g_autofree char *abs = NULL, *rel = NULL, *utf8 = NULL;

      json_builder_set_member_name (b, crease_project_role_key[role]);
      if (project->image_path[role] == NULL)
        {
          json_builder_add_null_value (b);
          continue;
        }
      abs = crease_project_canonical (project->image_path[role], NULL);
      rel = crease_project_relative_path (abs, dir);
      utf8 = g_filename_to_utf8 (rel, -1, NULL, NULL, NULL);
      if (utf8 == NULL)
        {
          g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                       _("The file name of the %s photo cannot be stored in a project: "
                       "rename “%s” to a name in UTF-8"), _(crease_role_name (role)), abs);
          return FALSE;
        }
      json_builder_add_string_value (b, utf8);
    }
  json_builder_end_object (b);
  return TRUE;
}

static void
add_landmarks (JsonBuilder *b, const CreaseProject *project)
{
  json_builder_set_member_name (b, "landmarks");
  json_builder_begin_object (b);
  for (int role = 0; role < 3; role++)
    {
      const CreaseLandmarks *l = project->landmarks[role];

      json_builder_set_member_name (b, crease_project_role_key[role]);
      if (l == NULL)
        {
          json_builder_add_null_value (b);
          continue;
        }
      json_builder_begin_array (b);
      for (int k = 0; k < l->n; k++)
        {
          json_builder_begin_array (b);
          crease_json_add_number (b, l->points[k].x);
          crease_json_add_number (b, l->points[k].y);
          json_builder_end_array (b);
        }
      json_builder_end_array (b);
    }
  json_builder_end_object (b);
}

/* "hand_placed", only when a point is: a project without marks is written as before. */
static void
add_hand (JsonBuilder *b, const CreaseProject *project)
{
  gboolean any = FALSE;

  for (int role = 0; role < 3; role++)
    any |= project->landmarks[role] && crease_landmarks_any_hand (project->landmarks[role]);
  if (!any)
    return;
  json_builder_set_member_name (b, "hand_placed");
  json_builder_begin_object (b);
  for (int role = 0; role < 3; role++)
    {
      const CreaseLandmarks *l = project->landmarks[role];

      if (l == NULL || !crease_landmarks_any_hand (l))
        continue;
      json_builder_set_member_name (b, crease_project_role_key[role]);
      json_builder_begin_array (b);
      for (int k = 0; k < l->n; k++)
        json_builder_add_boolean_value (b, crease_landmarks_is_hand (l, k));
      json_builder_end_array (b);
    }
  json_builder_end_object (b);
}

static gboolean
add_regions (JsonBuilder *b, const CreaseProject *project, GError **error)
{
  json_builder_set_member_name (b, "regions");
  json_builder_begin_object (b);
  json_builder_set_member_name (b, "names");
  json_builder_begin_object (b);
  for (int r = 1; r <= CREASE_PROJECT_MAX_NAMES; r++)
    if (project->region_name[r] != NULL)
      {
        g_autofree char *valid = g_utf8_make_valid (project->region_name[r], -1);
        char key[8];

        g_snprintf (key, sizeof key, "%d", r);
        json_builder_set_member_name (b, key);
        json_builder_add_string_value (b, valid);
      }
  json_builder_end_object (b);
  json_builder_set_member_name (b, "map");
  if (project->labels == NULL)
    json_builder_add_null_value (b);
  else
    {
      g_autofree char *b64 = labels_to_base64 (project->labels, error);

      if (b64 == NULL)
        return FALSE;
      json_builder_add_string_value (b, b64);
    }
  json_builder_end_object (b);
  return TRUE;
}

static void
add_parameters (JsonBuilder *b, const CreaseParams *params)
{
  json_builder_set_member_name (b, "parameters");
  json_builder_begin_object (b);
  crease_json_set_number (b, "d0", params->d0);
  crease_json_set_number (b, "eri_sigma", params->eri_sigma);
  crease_json_set_number (b, "eri_epsilon", params->eri_epsilon);
  crease_json_set_number (b, "md_gain", params->md_gain);
  crease_json_set_number (b, "md_width", params->md_width);
  crease_json_set_number (b, "intensity", params->intensity);
  json_builder_set_member_name (b, "lambda");
  json_builder_begin_object (b);
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (!isnan (params->lambda_override[r]))
      {
        char key[8];

        g_snprintf (key, sizeof key, "%d", r);
        crease_json_set_number (b, key, params->lambda_override[r]);
      }
  json_builder_end_object (b);
  /* The switches beyond the paper, only when set: a project without them (any older
   * one) takes the defaults, the improvements. Format 1 readers ignore them. */
  if (params->mouth != CREASE_MOUTH_AUTO)
    {
      json_builder_set_member_name (b, "mouth");
      json_builder_add_string_value (b, crease_mouth_mode_name (params->mouth));
    }
  if (params->align_source != CREASE_ALIGN_AUTO)
    {
      json_builder_set_member_name (b, "align_source");
      json_builder_add_string_value (b, crease_align_mode_name (params->align_source));
    }
  if (params->colour != CREASE_COLOUR_AUTO)
    {
      json_builder_set_member_name (b, "colour");
      json_builder_add_string_value (b, crease_colour_mode_name (params->colour));
    }
  if (params->detail != CREASE_DETAIL_AUTO)
    {
      json_builder_set_member_name (b, "detail");
      json_builder_add_string_value (b, crease_detail_mode_name (params->detail));
    }
  if (params->geometry != CREASE_GEOMETRY_MOTION)
    {
      json_builder_set_member_name (b, "geometry");
      json_builder_add_string_value (b, crease_geometry_name (params->geometry));
    }
  json_builder_end_object (b);
}

static gboolean
check_writable (const CreaseProject *project, const char *path, GError **error)
{
  const CreaseParams *p = &project->params;

  for (int role = 0; role < 3; role++)
    if (project->landmarks[role] != NULL && !landmarks_finite (project->landmarks[role]))
      {
        g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                     _("Cannot save “%s”: the %s landmarks are not all finite numbers"), path,
                     _(crease_role_name (role)));
        return FALSE;
      }
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (isinf (p->lambda_override[r]))
      {
        g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                     _("Cannot save “%s”: the lambda of region %d is infinite"), path, r);
        return FALSE;
      }
  {
    const char *name = !isfinite (p->d0) ? "d0" : !isfinite (p->eri_sigma) ? "eri_sigma"
                       : !isfinite (p->eri_epsilon) ? "eri_epsilon"
                       : !isfinite (p->md_gain) ? "md_gain"
                       : !isfinite (p->md_width) ? "md_width"
                       : !isfinite (p->intensity) ? "intensity" : NULL;

    if (name != NULL)
      {
        g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                     _("Cannot save “%s”: the parameter %s is not a finite number"), path, name);
        return FALSE;
      }
  }
  return TRUE;
}

gboolean
crease_project_save (const CreaseProject *project, const char *path, GError **error)
{
  g_autoptr (JsonBuilder) b = json_builder_new ();
  g_autofree char *abs = NULL, *dir = NULL, *text = NULL;
  g_autoptr (GError) local = NULL;
  gsize len = 0;

  g_return_val_if_fail (project != NULL && path != NULL, FALSE);
  g_return_val_if_fail (error == NULL || *error == NULL, FALSE);

  if (!check_writable (project, path, error))
    return FALSE;
  abs = crease_project_canonical (path, NULL);
  dir = g_path_get_dirname (abs);
  json_builder_begin_object (b);
  json_builder_set_member_name (b, "format");
  json_builder_add_int_value (b, CREASE_PROJECT_FORMAT);
  json_builder_set_member_name (b, "generator");
  json_builder_add_string_value (b, "Crease " PACKAGE_VERSION);
  if (!add_images (b, project, dir, &local))
    goto fail;
  add_landmarks (b, project);
  add_hand (b, project);
  if (!add_regions (b, project, &local))
    goto fail;
  add_parameters (b, &project->params);
  if (!crease_project_add_sequence (b, project, dir, &local))
    goto fail;
  json_builder_end_object (b);
  text = crease_json_to_data (b, &len);
  if (!g_file_set_contents_full (path, text, len, G_FILE_SET_CONTENTS_CONSISTENT, 0666,
                                 &local))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot save “%s”: %s"), path,
                   local->message);
      return FALSE;
    }
  return TRUE;

fail:
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED, _("Cannot save “%s”: %s"), path,
               local->message);
  return FALSE;
}
