/* SPDX-License-Identifier: GPL-3.0-or-later */
/* 8-bit label maps of wrinkle regions: allocation, comparison, PNG load/save. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <string.h>
#include <gdk-pixbuf/gdk-pixbuf.h>

#include "crease-error.h"
#include "crease-image.h"
#include "crease-image-private.h"

static void
pack_labels_row (const void *src, int y, guint8 *out)
{
  const CreaseLabels *labels = src;
  const guint8 *row = labels->data + (gsize) y * labels->width;

  memcpy (out, row, labels->width);
}

CreaseLabels *
crease_labels_new (int width, int height)
{
  CreaseLabels *labels;

  g_return_val_if_fail (width > 0 && height > 0, NULL);

  labels = g_new0 (CreaseLabels, 1);
  labels->width = width;
  labels->height = height;
  labels->data = g_malloc0 ((gsize) width * height);
  return labels;
}

CreaseLabels *
crease_labels_copy (const CreaseLabels *labels)
{
  CreaseLabels *copy;

  g_return_val_if_fail (labels != NULL, NULL);

  copy = crease_labels_new (labels->width, labels->height);
  memcpy (copy->data, labels->data, (gsize) labels->width * labels->height);
  return copy;
}

void
crease_labels_free (CreaseLabels *labels)
{
  if (labels == NULL)
    return;
  g_free (labels->data);
  g_free (labels);
}

gboolean
crease_labels_equal (const CreaseLabels *a, const CreaseLabels *b)
{
  g_return_val_if_fail (a != NULL && b != NULL, FALSE);

  return a->width == b->width && a->height == b->height &&
         memcmp (a->data, b->data, (gsize) a->width * a->height) == 0;
}

CreaseLabels *
crease_labels_load (const char *path, GError **error)
{
  g_autoptr (GdkPixbuf) pixbuf = NULL;
  g_autofree char *name = NULL;
  CreaseLabels *labels;
  gboolean is_png = FALSE;
  const guint8 *pixels;
  int width, height, stride, nc;

  g_return_val_if_fail (path != NULL, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  pixbuf = crease_image_load_pixbuf (path, &is_png, error);
  if (pixbuf == NULL)
    return NULL;
  name = g_filename_display_name (path);
  if (!is_png)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   _("Region map %s is not a PNG: a lossy format would blur the region "
                   "numbers; save it as an 8-bit grey PNG"), name);
      return NULL;
    }

  width = gdk_pixbuf_get_width (pixbuf);
  height = gdk_pixbuf_get_height (pixbuf);
  stride = gdk_pixbuf_get_rowstride (pixbuf);
  nc = gdk_pixbuf_get_n_channels (pixbuf);
  pixels = gdk_pixbuf_read_pixels (pixbuf);
  labels = g_new0 (CreaseLabels, 1);
  labels->width = width;
  labels->height = height;
  labels->data = g_try_malloc0 ((gsize) width * height);
  if (labels->data == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   _("Not enough memory to hold region map %s (%d × %d pixels)"), name, width,
                   height);
      g_free (labels);
      return NULL;
    }
  /* The alpha channel, if any, is ignored: the value is the region number. */
  for (int y = 0; y < height; y++)
    {
      const guint8 *row = pixels + (gsize) y * stride;

      for (int x = 0; x < width; x++, row += nc)
        {
          if (row[0] != row[1] || row[0] != row[2])
            {
              g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                           _("Region map %s is in colour (pixel %d, %d is %u, %u, %u): its "
                           "grey value must be the region number, save it as an 8-bit "
                           "grey PNG"), name, x, y, row[0], row[1], row[2]);
              crease_labels_free (labels);
              return NULL;
            }
          labels->data[(gsize) y * width + x] = row[0];
        }
    }
  return labels;
}

gboolean
crease_labels_save (const CreaseLabels *labels, const char *path, GError **error)
{
  g_autofree char *lower = NULL;
  RowSource rows = { 0 };

  g_return_val_if_fail (labels != NULL, FALSE);
  g_return_val_if_fail (path != NULL, FALSE);
  g_return_val_if_fail (error == NULL || *error == NULL, FALSE);

  lower = g_ascii_strdown (path, -1);
  if (!g_str_has_suffix (lower, ".png"))
    {
      g_autofree char *name = g_filename_display_name (path);

      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   _("Cannot save region map %s: its name must end in .png (a lossless format)"),
                   name);
      return FALSE;
    }
  rows = (RowSource) { labels->width, labels->height, labels, pack_labels_row, 1 };
  return crease_image_save_png (&rows, path, error);
}

GByteArray *
crease_labels_encode_png (const CreaseLabels *labels, GError **error)
{
  RowSource rows = { labels->width, labels->height, labels, pack_labels_row, 1 };

  return crease_png_encode (&rows, error);
}
