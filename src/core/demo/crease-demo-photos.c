/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The built-in demo on real photos: a London-set pair and a target embedded as a GResource. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include "crease-demo-resources.h"
#include "crease-demo.h"
#include "crease-error.h"

#define DEMO_PATH "/org/crease/Crease/demo/"

static GBytes *
lookup (const char *name, GError **error)
{
  g_autofree char *path = g_strconcat (DEMO_PATH, name, NULL);
  g_autoptr (GError) local = NULL;
  GBytes *bytes = g_resource_lookup_data (crease_demo_get_resource (), path,
                                          G_RESOURCE_LOOKUP_FLAGS_NONE, &local);

  if (bytes == NULL)
    g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                 _("The demo's %s is missing from this build (%s): reinstall Crease"), name,
                 local->message);
  return bytes;
}

static gboolean
load_role (CreaseRole role, CreaseInputs *inputs, GError **error)
{
  const char *name = crease_role_name (role);
  g_autofree char *base = g_strdelimit (g_strdup (name), " ", '-');
  g_autofree char *photo = g_strconcat (base, ".jpg", NULL);
  g_autofree char *points = g_strconcat (base, ".pts", NULL);
  g_autoptr (GBytes) image = lookup (photo, error);
  g_autoptr (GBytes) pts = image ? lookup (points, error) : NULL;
  gsize len;
  const guint8 *data;

  if (pts == NULL)
    return FALSE;
  data = g_bytes_get_data (image, &len);
  inputs->image[role] = crease_image_load_data_rgb8 (data, len, photo, error);
  if (inputs->image[role] == NULL)
    return FALSE;
  data = g_bytes_get_data (pts, &len);
  inputs->landmarks[role] = crease_landmarks_parse ((const char *) data, len, points, error);
  return inputs->landmarks[role] != NULL;
}

gboolean
crease_demo_photos (CreaseInputs *inputs, GError **error)
{
  g_autoptr (GBytes) regions = NULL;
  const guint8 *data;
  gsize len;

  g_return_val_if_fail (inputs != NULL, FALSE);
  for (int role = 0; role < 3; role++)
    if (!load_role (role, inputs, error))
      return FALSE;
  regions = lookup ("regions.png", error);
  if (regions == NULL)
    return FALSE;
  data = g_bytes_get_data (regions, &len);
  inputs->labels = crease_labels_load_data (data, len, "regions.png", error);
  if (inputs->labels == NULL)
    return FALSE;
  /* The skin texture that travels with 136's wrinkles would hide them (doc/algorithm.md
   * §5a): the demo shows the folds. */
  inputs->params.detail = CREASE_DETAIL_FOLDS;
  return TRUE;
}
