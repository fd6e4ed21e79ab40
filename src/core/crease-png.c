/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The PNG writer: libpng, Up filter, zlib level 1; 8-bit RGB or 8-bit grey. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <png.h>
#include <setjmp.h>
#include <zlib.h>

#include "crease-error.h"
#include "crease-image-private.h"

/* gdk-pixbuf's encoder (libpng's adaptive filters, zlib's default level) took ~65 ms on a
 * 1350² photo. The Up filter alone with zlib level 1 takes half that and gives a slightly
 * smaller file; `crease-cli bench` case (f) times it. */

static void
on_error (png_structp png, png_const_charp message)
{
  GError **error = png_get_error_ptr (png);

  g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED, _("libpng: %s"), message);
  png_longjmp (png, 1);
}

static void
on_warning (png_structp png, png_const_charp message)
{
  g_debug ("libpng: %s", message);
}

static void
append_to_array (png_structp png, png_bytep data, png_size_t length)
{
  g_byte_array_append (png_get_io_ptr (png), data, length);
}

static void
flush_nothing (png_structp png)
{
}

/* Everything between setjmp and the end; kept apart so that no local of the caller
 * changes after setjmp. */
static gboolean
encode (png_structp png, png_infop info, const RowSource *rows, guint8 *row,
        GByteArray *out)
{
  if (setjmp (png_jmpbuf (png)))
    return FALSE;
  png_set_write_fn (png, out, append_to_array, flush_nothing);
  png_set_IHDR (png, info, rows->width, rows->height, 8,
                rows->channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB,
                PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_filter (png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_set_compression_level (png, 1);
  png_set_compression_strategy (png, Z_DEFAULT_STRATEGY);
  png_set_compression_buffer_size (png, 1 << 18);
  png_write_info (png, info);
  for (int y = 0; y < rows->height; y++)
    {
      rows->pack (rows->src, y, row);
      png_write_row (png, row);
    }
  png_write_end (png, NULL);
  return TRUE;
}

GByteArray *
crease_png_encode (const RowSource *rows, GError **error)
{
  g_autofree guint8 *row = NULL;
  GByteArray *out = NULL;
  png_structp png;
  png_infop info = NULL;

  g_return_val_if_fail (rows != NULL && (rows->channels == 1 || rows->channels == 3), NULL);

  png = png_create_write_struct (PNG_LIBPNG_VER_STRING, error, on_error, on_warning);
  if (png != NULL)
    info = png_create_info_struct (png);
  if (info == NULL)
    {
      png_destroy_write_struct (&png, NULL);
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   _("Not enough memory to start a PNG encoder"));
      return NULL;
    }
  row = g_malloc ((gsize) rows->width * rows->channels);
  out = g_byte_array_sized_new ((gsize) rows->width * rows->height * rows->channels / 3 + 1024);
  if (!encode (png, info, rows, row, out))
    g_clear_pointer (&out, g_byte_array_unref);
  png_destroy_write_struct (&png, &info);
  return out;
}
