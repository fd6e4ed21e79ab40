/* SPDX-License-Identifier: GPL-3.0-or-later */
/* 8-bit label maps of wrinkle regions: allocation, comparison, PNG load/save, bounds,
 * crops, per-region boxes and counts, checks. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <png.h>
#include <setjmp.h>
#include <string.h>
#include <gdk-pixbuf/gdk-pixbuf.h>

#include "crease-error.h"
#include "crease-image-private.h"
#include "crease-labels.h"
#include "crease-parallel.h"

static void
pack_labels_row (const void *src, int y, guint8 *out)
{
  const CreaseLabels *labels = src;
  const guint8 *row = labels->data + (gsize) y * labels->width;

  memcpy (out, row, labels->width);
}

static CreaseLabels *
labels_new (int width, int height, gboolean zeroed)
{
  CreaseLabels *labels = g_new0 (CreaseLabels, 1);
  gsize n = (gsize) width * height;

  labels->width = width;
  labels->height = height;
  labels->data = zeroed ? g_malloc0 (n) : g_malloc (n);
  labels->refs = 1;
  return labels;
}

CreaseLabels *
crease_labels_new (int width, int height)
{
  g_return_val_if_fail (width > 0 && height > 0, NULL);

  return labels_new (width, height, TRUE);
}

/* Written whole, so not cleared first: a frame's map was cleared and then copied. */
CreaseLabels *
crease_labels_copy (const CreaseLabels *labels)
{
  CreaseLabels *copy;

  g_return_val_if_fail (labels != NULL, NULL);

  copy = labels_new (labels->width, labels->height, FALSE);
  memcpy (copy->data, labels->data, (gsize) labels->width * labels->height);
  return copy;
}

void
crease_labels_free (CreaseLabels *labels)
{
  if (labels == NULL || !g_atomic_int_dec_and_test (&labels->refs))
    return;
  g_free (labels->data);
  g_free (labels);
}

CreaseLabels *
crease_labels_ref (CreaseLabels *labels)
{
  g_return_val_if_fail (labels != NULL, NULL);

  g_atomic_int_inc (&labels->refs);
  return labels;
}

gboolean
crease_labels_is_shared (const CreaseLabels *labels)
{
  g_return_val_if_fail (labels != NULL, FALSE);
  return g_atomic_int_get ((gint *) &labels->refs) > 1;
}

CreaseLabels *
crease_labels_writable (CreaseLabels **labels)
{
  g_return_val_if_fail (labels != NULL && *labels != NULL, NULL);

  /* Only its holders can take a new reference, so once this one is the last, no other
   * thread can read what is written next. */
  if (crease_labels_is_shared (*labels))
    {
      CreaseLabels *own = crease_labels_copy (*labels);

      crease_labels_free (*labels);
      *labels = own;
    }
  return *labels;
}

gboolean
crease_labels_equal (const CreaseLabels *a, const CreaseLabels *b)
{
  g_return_val_if_fail (a != NULL && b != NULL, FALSE);

  return a->width == b->width && a->height == b->height &&
         memcmp (a->data, b->data, (gsize) a->width * a->height) == 0;
}

static CreaseLabels *
labels_try_new (int width, int height, const char *name, GError **error)
{
  CreaseLabels *labels = g_new0 (CreaseLabels, 1);

  labels->width = width;
  labels->height = height;
  labels->refs = 1;
  /* Not cleared: both readers write every pixel. */
  labels->data = crease_try_alloc_bytes ((gsize) width * height);
  if (labels->data == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   _("Not enough memory to hold region map %s (%d × %d pixels)"), name, width,
                   height);
      g_free (labels);
      return NULL;
    }
  return labels;
}

typedef struct {
  const guint8 *data;
  gsize len, at;
  char message[200];
  jmp_buf jump;
} PngSource;

static void
png_read_memory (png_structp png, png_bytep out, png_size_t n)
{
  PngSource *src = png_get_io_ptr (png);

  if (n > src->len - src->at)
    png_error (png, "the data ends early");
  memcpy (out, src->data + src->at, n);
  src->at += n;
}

static void
png_on_error (png_structp png, png_const_charp message)
{
  PngSource *src = png_get_error_ptr (png);

  g_strlcpy (src->message, message, sizeof src->message);
  longjmp (src->jump, 1);
}

static void
png_on_warning (png_structp png, png_const_charp message)
{
}

/* Everything between setjmp and the end, apart so that no local of the caller changes
 * after setjmp. FALSE on a libpng error; *@grey says whether the PNG is grey of 1 to 8
 * bits, the kind read here, into *@labels (NULL when out of memory). Values under 8 bits
 * are the stored ones (png_set_packing, no scaling): gdk-pixbuf would stretch a 4-bit 5
 * to 85, another region. */
static gboolean
read_grey (png_structp png, png_infop info, PngSource *src, const char *name,
           gboolean *grey, CreaseLabels **labels, GError **error)
{
  png_uint_32 width, height;
  int depth, colour, interlace, passes;

  if (setjmp (src->jump) != 0)
    return FALSE;
  png_set_read_fn (png, src, png_read_memory);
  png_read_info (png, info);
  png_get_IHDR (png, info, &width, &height, &depth, &colour, &interlace, NULL, NULL);
  if (depth > 8)
    {
      /* gdk-pixbuf would keep the high byte, so values under 256 would all read as 0. */
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   _("Region map %s is a %d-bit PNG: its grey value must be the region "
                     "number in 8 bits, save it as an 8-bit grey PNG"), name, depth);
      *grey = TRUE;
      return TRUE;
    }
  *grey = depth <= 8 && colour == PNG_COLOR_TYPE_GRAY
          && width <= G_MAXINT && height <= G_MAXINT;
  if (!*grey || !(*labels = labels_try_new (width, height, name, error)))
    return TRUE;
  if (depth < 8)
    png_set_packing (png);
  passes = png_set_interlace_handling (png);
  png_read_update_info (png, info);
  for (int pass = 0; pass < passes; pass++)
    for (png_uint_32 y = 0; y < height; y++)
      png_read_row (png, (*labels)->data + (gsize) y * width, NULL);
  png_read_end (png, NULL);
  return TRUE;
}

typedef enum { GREY_READ, GREY_FAILED, NOT_GREY } GreyResult;

/* A grey PNG (what Crease writes: 8 bits) read straight into the map with libpng, no
 * transform asked: the values gdk-pixbuf gives (it applies no gamma, and a tRNS chunk
 * only adds an alpha channel, which is ignored), without an RGB copy of the frame
 * (through gdk-pixbuf, a 12 MP map took a third of bench case (i)'s loading). */
static GreyResult
load_grey_png (const CreaseImageFile *file, CreaseLabels **labels, GError **error)
{
  PngSource src = { (const guint8 *) file->contents, file->len, 0 };
  png_structp png;
  png_infop info = NULL;
  gboolean ok, grey = FALSE;

  *labels = NULL;
  png = png_create_read_struct (PNG_LIBPNG_VER_STRING, &src, png_on_error, png_on_warning);
  if (png != NULL)
    info = png_create_info_struct (png);
  if (info == NULL)
    {
      png_destroy_read_struct (&png, NULL, NULL);
      return NOT_GREY;     /* left to gdk-pixbuf */
    }
  ok = read_grey (png, info, &src, file->name, &grey, labels, error);
  png_destroy_read_struct (&png, &info, NULL);
  if (!ok)
    {
      g_clear_pointer (labels, crease_labels_free);
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   _("%s is corrupt (%s): re-export or re-download it"), file->name,
                   src.message);
      return GREY_FAILED;
    }
  return !grey ? NOT_GREY : *labels ? GREY_READ : GREY_FAILED;
}

static CreaseLabels *
labels_from_pixbuf (GdkPixbuf *pixbuf, const char *name, GError **error)
{
  int width = gdk_pixbuf_get_width (pixbuf), height = gdk_pixbuf_get_height (pixbuf);
  int stride = gdk_pixbuf_get_rowstride (pixbuf), nc = gdk_pixbuf_get_n_channels (pixbuf);
  const guint8 *pixels = gdk_pixbuf_read_pixels (pixbuf);
  CreaseLabels *labels = labels_try_new (width, height, name, error);

  if (labels == NULL)
    return NULL;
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

static CreaseLabels *
load_file (const CreaseImageFile *file, GError **error)
{
  g_autoptr (GdkPixbuf) pixbuf = NULL;
  CreaseLabels *labels = NULL;
  gboolean is_png = g_strcmp0 (file->format, "png") == 0;

  if (is_png)
    {
      /* The checks gdk-pixbuf's path makes first (a PNG cut short) */
      if (!crease_image_data_check (file->format, file->name, (const guint8 *) file->contents,
                                    file->len, error))
        return NULL;
      switch (load_grey_png (file, &labels, error))
        {
        case GREY_READ: return labels;
        case GREY_FAILED: return NULL;
        case NOT_GREY: break;
        }
    }
  pixbuf = crease_image_file_decode (file, &is_png, NULL, error);
  if (pixbuf == NULL)
    return NULL;
  if (!is_png)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   _("Region map %s is not a PNG: a lossy format would blur the region "
                   "numbers; save it as an 8-bit grey PNG"), file->name);
      return NULL;
    }
  return labels_from_pixbuf (pixbuf, file->name, error);
}

CreaseLabels *
crease_labels_load (const char *path, GError **error)
{
  CreaseImageFile file;
  CreaseLabels *labels = NULL;

  g_return_val_if_fail (path != NULL, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  if (crease_image_file_read (path, TRUE, &file, error))
    labels = load_file (&file, error);
  crease_image_file_clear (&file);
  return labels;
}

CreaseLabels *
crease_labels_load_data (const guint8 *data, gsize len, const char *name, GError **error)
{
  CreaseImageFile file;
  CreaseLabels *labels;

  g_return_val_if_fail (data != NULL && name != NULL, NULL);
  crease_image_file_from_data (data, len, name, &file);
  labels = load_file (&file, error);
  crease_image_file_clear (&file);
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

gboolean
crease_labels_any (const CreaseLabels *labels)
{
  if (labels == NULL)
    return FALSE;
  for (int y = 0; y < labels->height; y++)
    if (crease_next_nonzero (labels->data + (gsize) y * labels->width, 0, labels->width)
        < labels->width)
      return TRUE;
  return FALSE;
}

/* The last nonzero of @row before @width, or -1. */
static int
last_nonzero (const guint8 *row, int width)
{
  int x = width;

  while (x >= 8)
    {
      guint64 word;

      memcpy (&word, row + x - 8, sizeof word);
      if (word != 0)
        break;
      x -= 8;
    }
  while (x > 0 && row[x - 1] == 0)
    x--;
  return x - 1;
}

gboolean
crease_labels_bounds (const CreaseLabels *labels, CreaseRect *box)
{
  int x0 = labels->width, y0 = labels->height, x1 = -1, y1 = -1;

  for (int y = 0; y < labels->height; y++)
    {
      const guint8 *row = labels->data + (gsize) y * labels->width;
      int first = crease_next_nonzero (row, 0, labels->width);

      if (first == labels->width)
        continue;
      x0 = MIN (x0, first);
      x1 = MAX (x1, last_nonzero (row, labels->width));
      y0 = MIN (y0, y);
      y1 = y;
    }
  if (x1 < 0)
    return FALSE;
  *box = (CreaseRect) { x0, y0, x1 - x0 + 1, y1 - y0 + 1 };
  return TRUE;
}

gboolean
crease_labels_bounds_grown (const CreaseLabels *labels, int margin, CreaseRect *box)
{
  CreaseRect b;
  int x0, y0, x1, y1;

  if (!crease_labels_bounds (labels, &b))
    return FALSE;
  x0 = MAX (0, b.x - margin);
  y0 = MAX (0, b.y - margin);
  x1 = MIN (labels->width - 1, b.x + b.width - 1 + margin);
  y1 = MIN (labels->height - 1, b.y + b.height - 1 + margin);
  *box = (CreaseRect) { x0, y0, x1 - x0 + 1, y1 - y0 + 1 };
  return TRUE;
}

CreaseLabels *
crease_labels_crop (const CreaseLabels *labels, const CreaseRect *box)
{
  CreaseLabels *out;

  g_return_val_if_fail (box->width > 0 && box->height > 0, NULL);
  out = labels_new (box->width, box->height, FALSE);
  for (int y = 0; y < box->height; y++)
    memcpy (out->data + (gsize) y * box->width,
            labels->data + (gsize) (box->y + y) * labels->width + box->x, box->width);
  return out;
}

CreaseBox
crease_labels_diff (const CreaseLabels *a, const CreaseLabels *b, gboolean in[CREASE_MAX_REGIONS])
{
  gsize n = (gsize) a->width * a->height, i = 0;
  CreaseBox box = { G_MAXINT, G_MAXINT, -1, -1 };

  while (i < n)
    {
      guint64 wa, wb;

      /* Words equal in both are skipped: most of an edit's map is unchanged. */
      if (i + 8 <= n)
        {
          memcpy (&wa, a->data + i, 8);
          memcpy (&wb, b->data + i, 8);
          if (wa == wb)
            {
              i += 8;
              continue;
            }
        }
      if (a->data[i] != b->data[i])
        {
          int x = (int) (i % a->width), y = (int) (i / a->width);

          if (in != NULL)
            in[a->data[i]] = in[b->data[i]] = TRUE;
          box.x0 = MIN (box.x0, x);
          box.y0 = MIN (box.y0, y);
          box.x1 = MAX (box.x1, x);
          box.y1 = MAX (box.y1, y);
        }
      i++;
    }
  if (in != NULL)
    in[0] = FALSE;
  return box;
}

void
crease_labels_histogram (const CreaseLabels *labels, gsize counts[CREASE_MAX_REGIONS])
{
  gsize bm = 0;

  memset (counts, 0, CREASE_MAX_REGIONS * sizeof counts[0]);
  g_return_if_fail (labels != NULL);

  for (int y = 0; y < labels->height; y++)
    {
      const guint8 *row = labels->data + (gsize) y * labels->width;

      for (int x = crease_next_nonzero (row, 0, labels->width); x < labels->width;
           x = crease_next_nonzero (row, x + 1, labels->width))
        {
          counts[row[x]]++;
          bm++;
        }
    }
  counts[0] = (gsize) labels->width * labels->height - bm;
}

/* Sets @error to @message with its first letter capitalised, as @what starts it. */
static void
set_labels_error (GError **error, CreaseErrorCode code, char *message)
{
  message[0] = g_ascii_toupper (message[0]);
  g_set_error_literal (error, CREASE_ERROR, code, message);
  g_free (message);
}

gboolean
crease_labels_check (const CreaseLabels *labels, int width, int height,
                     const char *what, GError **error)
{
  g_return_val_if_fail (labels != NULL, FALSE);
  g_return_val_if_fail (error == NULL || *error == NULL, FALSE);

  if (what == NULL || *what == '\0')
    what = "the region map";

  if (labels->width != width || labels->height != height)
    {
      set_labels_error (error, CREASE_ERROR_SIZE_MISMATCH,
                        g_strdup_printf ("%s is %d×%d but the source expression is %d×%d: "
                                         "repaint or resize it",
                                         what, labels->width, labels->height, width, height));
      return FALSE;
    }

  if (crease_labels_any (labels))
    return TRUE;
  set_labels_error (error, CREASE_ERROR_REGIONS,
                    g_strdup_printf ("%s has no region painted: paint at least one "
                                     "wrinkle region", what));
  return FALSE;
}

void
crease_labels_boxes (const CreaseLabels *labels, CreaseBox boxes[CREASE_MAX_REGIONS],
                     CreaseBox *all)
{
  CreaseBox bm = { labels->width, labels->height, -1, -1 };

  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    boxes[r] = bm;

  for (int y = 0; y < labels->height; y++)
    {
      const guint8 *row = labels->data + (gsize) y * labels->width;
      int x = crease_next_nonzero (row, 0, labels->width);

      while (x < labels->width)
        {
          int end = crease_run_end (row, x, labels->width);
          CreaseBox *b = &boxes[row[x]];

          b->x0 = MIN (b->x0, x);
          b->x1 = MAX (b->x1, end - 1);
          b->y0 = MIN (b->y0, y);
          b->y1 = y;
          bm.x0 = MIN (bm.x0, x);
          bm.x1 = MAX (bm.x1, end - 1);
          bm.y0 = MIN (bm.y0, y);
          bm.y1 = y;
          x = crease_next_nonzero (row, end, labels->width);
        }
    }
  if (all != NULL)
    *all = bm;
}
