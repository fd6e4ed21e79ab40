/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Private to the image, label-map and PNG units: the row source, loader and writer. */
#pragma once

#include <gdk-pixbuf/gdk-pixbuf.h>

#include "crease-image.h"

G_BEGIN_DECLS

/* Rows of 8-bit RGB or grey to be written out, produced one at a time from an image or
 * labels. */
typedef struct {
  int width;
  int height;
  const void *src;
  void (*pack) (const void *src, int y, guint8 *out);   /* channels * width bytes of row y */
  int channels;                                          /* 3 (RGB) or 1 (grey) */
} RowSource;

/* Reads @path with gdk-pixbuf after checking that it is readable, within
 * CREASE_MAX_PIXELS and not cut short, and applies its EXIF orientation; *@is_png
 * (may be NULL) says whether it was a PNG. Errors as crease_image_load().
 * Returns (transfer full) or NULL. */
GdkPixbuf *crease_image_load_pixbuf (const char *path, gboolean *is_png, GError **error);

/* In crease-image-check.c. Fails with CREASE_ERROR_FORMAT, naming @name, when the data
 * of a "png" or "jpeg" (gdk-pixbuf's format names) is cut short: a PNG without IEND or
 * whose IDAT data inflates to fewer bytes than its rows, a JPEG without EOI or whose
 * scan ends before the last row. Other formats pass. */
gboolean crease_image_data_check (const char *format, const char *name, const guint8 *data,
                                  gsize len, GError **error);
/* Encodes @rows as PNG or JPEG by the extension of @path (crease_image_encode()). */
GBytes *crease_image_encode_rows (const RowSource *rows, const char *path, GError **error);

/* Row @y of a compact image, 3 * width bytes of RGB. */
const guint8 *crease_image_compact_row (const CreaseImage *image, int y);
/* Returns (transfer full) a float copy of the compact @image. */
CreaseImage *crease_image_compact_to_float (const CreaseImage *image);

/* Encodes @rows as PNG (crease_png_encode()) and writes it to @path atomically. */
gboolean crease_image_save_png (const RowSource *rows, const char *path, GError **error);

/* Encodes @rows as an 8-bit RGB or grey PNG (libpng, Up filter, zlib level 1).
 * Returns (transfer full) or NULL. */
GByteArray *crease_png_encode (const RowSource *rows, GError **error);

/* @labels as an 8-bit grey PNG, the grey value the region number. Returns (transfer full)
 * or NULL. */
GByteArray *crease_labels_encode_png (const CreaseLabels *labels, GError **error);

G_END_DECLS
