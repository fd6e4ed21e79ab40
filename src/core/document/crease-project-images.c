/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The project's images: its embedded region map decoded, and its photos loaded. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <string.h>

#include <gdk-pixbuf/gdk-pixbuf.h>

#include "crease-error.h"
#include "crease-project.h"
#include "crease-project-private.h"

static guint32
read_be32 (const guchar *p)
{
  return (guint32) p[0] << 24 | (guint32) p[1] << 16 | (guint32) p[2] << 8 | p[3];
}

/* Decodes the embedded PNG; its size is read from the header first so that a small file
 * claiming a huge image is refused before anything is allocated. */
CreaseLabels *
crease_project_labels_from_png (const guchar *png, gsize len, GError **error)
{
  static const guchar signature[8] = { 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
  g_autoptr (GdkPixbufLoader) loader = NULL;
  g_autoptr (CreaseLabels) labels = NULL;
  GdkPixbuf *pixbuf;
  guint32 width, height;
  const guint8 *pixels;
  int stride, nc;

  if (len < 24 || memcmp (png, signature, 8) != 0 || memcmp (png + 12, "IHDR", 4) != 0)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT, _("it is not a PNG image"));
      return NULL;
    }
  width = read_be32 (png + 16);
  height = read_be32 (png + 20);
  if (width == 0 || height == 0 || width > G_MAXINT || height > G_MAXINT
      || (guint64) width * height > CREASE_MAX_PIXELS)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_TOO_LARGE,
                   _("its size %u×%u is out of range"), width, height);
      return NULL;
    }
  if (!crease_image_data_check ("png", "embedded", png, len, NULL))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT, _("its PNG data is cut short"));
      return NULL;
    }
  loader = gdk_pixbuf_loader_new_with_type ("png", error);
  if (loader == NULL)
    return NULL;
  if (!gdk_pixbuf_loader_write (loader, png, len, error))
    {
      gdk_pixbuf_loader_close (loader, NULL);
      return NULL;
    }
  if (!gdk_pixbuf_loader_close (loader, error))
    return NULL;
  pixbuf = gdk_pixbuf_loader_get_pixbuf (loader);
  if (pixbuf == NULL || gdk_pixbuf_get_bits_per_sample (pixbuf) != 8)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT, _("it is not an 8-bit image"));
      return NULL;
    }
  labels = crease_labels_new (gdk_pixbuf_get_width (pixbuf), gdk_pixbuf_get_height (pixbuf));
  pixels = gdk_pixbuf_read_pixels (pixbuf);
  stride = gdk_pixbuf_get_rowstride (pixbuf);
  nc = gdk_pixbuf_get_n_channels (pixbuf);
  for (int y = 0; y < labels->height; y++)
    for (int x = 0; x < labels->width; x++)
      {
        const guint8 *p = pixels + (gsize) y * stride + (gsize) x * nc;

        if (nc >= 3 && (p[0] != p[1] || p[0] != p[2]))
          {
            g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                         _("pixel (%d, %d) is not grey (R = G = B is the region number)"), x, y);
            return NULL;
          }
        labels->data[(gsize) y * labels->width + x] = p[0];
      }
  return g_steal_pointer (&labels);
}

static void
add_problem (GPtrArray *problems, GError *error)
{
  if (problems != NULL)
    g_ptr_array_add (problems, error);
  else
    g_error_free (error);
}

/* How a project's photos are loaded. */
typedef enum {
  LOAD_FLOAT,     /* crease_image_load() */
  LOAD_OPEN,      /* only opened (crease_photo_open()) for its size; decoded later */
  LOAD_RGB8,      /* crease_image_load_rgb8(): the editor's, whole and compact */
} LoadMode;

/* Loads photo @role into @inputs as @mode says, its size into @size, with its landmarks
 * when they fit it. */
static gboolean
load_photo (const CreaseProject *project, int role, LoadMode mode, CreaseInputs *inputs,
            int size[2], GPtrArray *problems)
{
  g_autoptr (GError) error = NULL;
  g_autoptr (CreasePhoto) photo = NULL;
  CreaseImage *image = NULL;

  if (mode == LOAD_OPEN)
    photo = crease_photo_open (project->image_path[role], &error);
  else if (mode == LOAD_RGB8)
    image = crease_image_load_rgb8 (project->image_path[role], &error);
  else
    image = crease_image_load (project->image_path[role], &error);
  if (image == NULL && photo == NULL)
    {
      add_problem (problems, g_error_new (CREASE_ERROR, error->code,
                                          _("The %s photo could not be loaded: %s"),
                                          _(crease_role_name (role)), error->message));
      return FALSE;
    }
  if (photo != NULL)
    crease_photo_size (photo, &size[0], &size[1]);
  else
    {
      inputs->image[role] = image;
      size[0] = image->width;
      size[1] = image->height;
    }
  if (project->landmarks[role] == NULL)
    return TRUE;
  if (!crease_landmarks_check (project->landmarks[role], size[0], size[1],
                               _(crease_role_name (role)), &error))
    {
      add_problem (problems, g_error_new (CREASE_ERROR, error->code,
                                          _("%s (the %s landmarks are left out)"),
                                          error->message, _(crease_role_name (role))));
      return FALSE;
    }
  inputs->landmarks[role] = crease_landmarks_copy (project->landmarks[role]);
  return TRUE;
}

static gboolean
load_images (const CreaseProject *project, CreaseInputs *inputs, GPtrArray *problems,
             gboolean skip_missing, LoadMode mode)
{
  gboolean complete = TRUE, loaded[3] = { FALSE, FALSE, FALSE };
  int size[3][2] = { { 0 } };

  g_return_val_if_fail (project != NULL && inputs != NULL, FALSE);

  crease_inputs_clear (inputs);
  inputs->params = project->params;
  for (int role = 0; role < 3; role++)
    {
      const char *path = project->image_path[role];

      if (path == NULL)
        {
          /* landmarks without a photo (a saved demo) have nothing to fit */
          complete &= project->landmarks[role] == NULL;
          continue;
        }
      /* A photo the project reading found missing or not a file is reported once. */
      if (skip_missing && !g_file_test (path, G_FILE_TEST_IS_REGULAR))
        complete = FALSE;
      else if (!(loaded[role] = load_photo (project, role, mode, inputs, size[role],
                                            problems)))
        complete = FALSE;
      /* a photo whose landmarks were left out is still loaded */
      loaded[role] = loaded[role] || size[role][0] > 0;
    }
  if (project->labels != NULL && !loaded[CREASE_ROLE_SE])
    return FALSE;
  if (project->labels != NULL
      && (size[CREASE_ROLE_SE][0] != project->labels->width
          || size[CREASE_ROLE_SE][1] != project->labels->height))
    {
      add_problem (problems, g_error_new (CREASE_ERROR, CREASE_ERROR_SIZE_MISMATCH,
                                          _("The region map is %d×%d pixels but the source "
                                          "expression photo is %d×%d: the map is left out"),
                                          project->labels->width, project->labels->height,
                                          size[CREASE_ROLE_SE][0], size[CREASE_ROLE_SE][1]));
      return FALSE;
    }
  if (project->labels != NULL)
    inputs->labels = crease_labels_copy (project->labels);
  return complete;
}

/* The photos of a whole project, compact, the sources only in their face boxes. */
static gboolean
decode_photos (const CreaseProject *project, CreaseInputs *inputs, GPtrArray *problems)
{
  g_autoptr (GError) error = NULL;

  /* A photo without a path (a saved demo) is left unset, as crease_project_load_images()
   * leaves it, for the pipeline to name. */
  for (int role = 0; role < 3; role++)
    if (project->image_path[role] == NULL)
      return TRUE;
  if (crease_inputs_load_photos (inputs, (const char *const *) project->image_path, &error))
    return TRUE;
  add_problem (problems, g_steal_pointer (&error));
  return FALSE;
}

gboolean
crease_project_load_photos (const CreaseProject *project, CreaseInputs *inputs,
                            GPtrArray *problems)
{
  return load_images (project, inputs, problems, FALSE, LOAD_OPEN)
         && decode_photos (project, inputs, problems);
}

gboolean
crease_project_load_images (const CreaseProject *project, CreaseInputs *inputs,
                            GPtrArray *problems)
{
  return load_images (project, inputs, problems, FALSE, LOAD_FLOAT);
}

gboolean
crease_project_open_photos (const CreaseProject *project, CreaseInputs *inputs,
                            GPtrArray *problems)
{
  return load_images (project, inputs, problems, TRUE, LOAD_RGB8);
}

gboolean
crease_project_has_outside (const CreaseProject *project)
{
  return project->outside[0] || project->outside[1] || project->outside[2]
         || project->sequence_outside;
}

CreaseProject *
crease_project_open (const char *path, CreaseInputs *inputs, gboolean allow_outside,
                     GPtrArray *problems, GError **error)
{
  g_autoptr (CreaseProject) project = crease_project_load (path, problems, error);

  if (project == NULL)
    return NULL;
  for (int role = 0; role < 3 && !allow_outside; role++)
    if (project->outside[role])
      {
        g_autofree char *name = g_filename_display_name (project->image_path[role]);
        g_autofree char *file = crease_project_canonical (path, NULL);
        g_autofree char *dir = g_path_get_dirname (file);
        g_autofree char *folder = g_filename_display_name (dir);

        g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                     _("%s names the %s photo “%s”, outside its folder “%s”: move the photo "
                     "into that folder, or open it only if you trust the project"),
                     path, _(crease_role_name (role)), name, folder);
        return NULL;
      }
  crease_project_open_photos (project, inputs, problems);
  return g_steal_pointer (&project);
}
