/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Compact (8-bit) photos: loading, cropping to float Y,U,V in a box, pasting a result in. */
#include "config.h"

#include <string.h>

#include <glib/gi18n-lib.h>

#include "crease-error.h"
#include "crease-file.h"
#include "crease-image.h"
#include "crease-image-private.h"

gboolean
crease_image_is_compact (const CreaseImage *image)
{
  g_return_val_if_fail (image != NULL, FALSE);

  return image->data == NULL;
}

const guint8 *
crease_image_compact_row (const CreaseImage *image, int y)
{
  return image->bytes + (gsize) y * image->stride;
}

/* Takes @pixbuf. 3-channel pixbufs are kept as they are (no copy); others are packed. */
CreaseImage *
crease_image_compact_from_pixbuf (GdkPixbuf *pixbuf)
{
  CreaseImage *image = g_new0 (CreaseImage, 1);
  int nc = gdk_pixbuf_get_n_channels (pixbuf);

  image->width = gdk_pixbuf_get_width (pixbuf);
  image->height = gdk_pixbuf_get_height (pixbuf);
  image->channels = 3;
  g_atomic_ref_count_init (&image->ref_count);
  if (nc == 3)
    {
      image->bytes = gdk_pixbuf_get_pixels (pixbuf);
      image->stride = gdk_pixbuf_get_rowstride (pixbuf);
      image->owner = pixbuf;
      return image;
    }
  image->stride = (gsize) image->width * 3;
  image->bytes = g_try_malloc (image->stride * image->height);
  if (image->bytes == NULL)
    {
      g_object_unref (pixbuf);
      g_free (image);
      return NULL;
    }
  for (int y = 0; y < image->height; y++)
    {
      const guint8 *in = gdk_pixbuf_read_pixels (pixbuf) + (gsize) y * gdk_pixbuf_get_rowstride (pixbuf);
      guint8 *out = image->bytes + (gsize) y * image->stride;

      for (int x = 0; x < image->width; x++, in += nc, out += 3)
        memcpy (out, in, 3);
    }
  g_object_unref (pixbuf);
  return image;
}

struct _CreasePhoto {
  CreaseImageFile file;
  CreaseJpegInfo jpeg;     /* jpeg.supported: decoded here, box by box */
  GdkPixbuf *pixbuf;       /* otherwise: decoded by gdk-pixbuf at opening, upright */
  char *warning;           /* CreaseImage.warning of its decodes */
  int width, height;       /* upright */
};

void
crease_photo_free (CreasePhoto *photo)
{
  if (photo == NULL)
    return;
  crease_image_file_clear (&photo->file);
  g_clear_object (&photo->pixbuf);
  g_free (photo->warning);
  g_free (photo);
}

static gboolean
open_jpeg (CreasePhoto *photo, GError **error)
{
  CreaseImageFile *f = &photo->file;
  CreaseJpegInfo *info = &photo->jpeg;

  if (g_strcmp0 (f->format, "jpeg") != 0
      || !crease_jpeg_read_info ((const guint8 *) f->contents, f->len, info)
      || !info->supported || info->width != f->width || info->height != f->height)
    {
      info->supported = FALSE;
      return TRUE;
    }
  /* The cheap half of crease_image_data_check(); a scan that ends early is found by
   * the decoding itself, in the rows it reads. */
  if (!crease_jpeg_has_eoi ((const guint8 *) f->contents, f->len))
    {
      crease_image_cut_error (f->name, "its end-of-image marker is missing", error);
      return FALSE;
    }
  photo->width = crease_jpeg_turned (info) ? info->height : info->width;
  photo->height = crease_jpeg_turned (info) ? info->width : info->height;
  return TRUE;
}

CreasePhoto *
crease_photo_open (const char *path, GError **error)
{
  CreasePhoto *photo;

  g_return_val_if_fail (path != NULL, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  photo = g_new0 (CreasePhoto, 1);
  if (!crease_image_file_read (path, FALSE, &photo->file, error)
      || !open_jpeg (photo, error))
    goto fail;
  if (photo->jpeg.supported)
    return photo;
  if (!crease_image_file_check_memory (&photo->file, photo->file.width, photo->file.height,
                                       error)
      || !(photo->pixbuf = crease_image_file_decode (&photo->file, NULL, &photo->warning,
                                                          error)))
    goto fail;
  g_clear_pointer (&photo->file.contents, g_free);
  photo->width = gdk_pixbuf_get_width (photo->pixbuf);
  photo->height = gdk_pixbuf_get_height (photo->pixbuf);
  return photo;

fail:
  crease_photo_free (photo);
  return NULL;
}

void
crease_photo_size (const CreasePhoto *photo, int *width, int *height)
{
  *width = photo->width;
  *height = photo->height;
}

static CreaseImage *
no_memory (const char *name, GError **error)
{
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED, _("Not enough memory to hold %s"),
               name);
  return NULL;
}

static CreaseImage *
compact_from_rgb (guint8 *rgb, int width, int height)
{
  CreaseImage *image = g_new0 (CreaseImage, 1);

  image->width = width;
  image->height = height;
  image->channels = 3;
  image->stride = (gsize) width * 3;
  image->bytes = rgb;
  g_atomic_ref_count_init (&image->ref_count);
  return image;
}

/* The stored pixels of @box turned upright by gdk-pixbuf itself, as the whole photo
 * would be: cropping and turning commute. (Copied into a pixbuf of gdk-pixbuf's own
 * rowstride: its flips read whole padded rows.) Takes @rgb. */
static CreaseImage *
turn_upright (const CreasePhoto *photo, guint8 *rgb, const CreaseRect *stored)
{
  g_autoptr (GdkPixbuf) raw = gdk_pixbuf_new (GDK_COLORSPACE_RGB, FALSE, 8, stored->width,
                                              stored->height);
  char text[4];

  if (raw == NULL)
    {
      g_free (rgb);
      return NULL;
    }
  for (int y = 0; y < stored->height; y++)
    memcpy (gdk_pixbuf_get_pixels (raw) + (gsize) y * gdk_pixbuf_get_rowstride (raw),
            rgb + (gsize) y * stored->width * 3, (gsize) stored->width * 3);
  g_free (rgb);
  g_snprintf (text, sizeof text, "%d", photo->jpeg.orientation);
  gdk_pixbuf_set_option (raw, "orientation", text);
  return crease_image_compact_from_pixbuf (gdk_pixbuf_apply_embedded_orientation (raw));
}

CreaseImage *
crease_photo_decode (const CreasePhoto *photo, const CreaseRect *box, GError **error)
{
  CreaseRect all = { 0, 0, photo->width, photo->height }, stored;
  CreaseImage *image;
  guint8 *rgb;

  g_return_val_if_fail (photo != NULL, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);
  if (box == NULL)
    box = &all;
  g_return_val_if_fail (box->x >= 0 && box->y >= 0 && box->width > 0 && box->height > 0, NULL);
  g_return_val_if_fail (box->x + box->width <= photo->width
                        && box->y + box->height <= photo->height, NULL);

  if (!photo->jpeg.supported)
    {
      CreaseImage *whole = crease_image_compact_from_pixbuf (g_object_ref (photo->pixbuf));

      if (whole == NULL)
        return no_memory (photo->file.name, error);
      whole->warning = g_strdup (photo->warning);
      if (crease_rect_equal (box, &all))
        return whole;
      image = crease_image_crop_compact (whole, box);
      crease_image_unref (whole);
      return image;
    }
  if (!crease_image_file_check_memory (&photo->file, box->width, box->height, error))
    return NULL;
  stored = crease_jpeg_stored_box (&photo->jpeg, box);
  rgb = crease_jpeg_decode_box ((const guint8 *) photo->file.contents, photo->file.len,
                                &stored, photo->file.name, error);
  if (rgb == NULL)
    return NULL;
  if (photo->jpeg.orientation >= 2 && photo->jpeg.orientation <= 8)
    image = turn_upright (photo, rgb, &stored);
  else
    image = compact_from_rgb (rgb, box->width, box->height);
  return image ? image : no_memory (photo->file.name, error);
}

CreaseImage *
crease_image_load_compact (const char *path, GError **error)
{
  g_autoptr (CreasePhoto) photo = NULL;

  g_return_val_if_fail (path != NULL, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  photo = crease_photo_open (path, error);
  return photo ? crease_photo_decode (photo, NULL, error) : NULL;
}

CreaseImage *
crease_image_compact_to_float (const CreaseImage *image)
{
  CreaseImage *out = crease_image_new (image->width, image->height, 3);
  gsize n = crease_image_n_pixels (out);

  for (int y = 0; y < image->height; y++)
    {
      const guint8 *row = crease_image_compact_row (image, y);
      float *o = out->data + (gsize) y * image->width;

      for (int x = 0; x < image->width; x++, row += 3)
        {
          o[x] = row[0];
          o[n + x] = row[1];
          o[2 * n + x] = row[2];
        }
    }
  out->warning = g_strdup (image->warning);
  return out;
}

CreaseImage *
crease_image_to_float (CreaseImage *image)
{
  g_return_val_if_fail (image != NULL, NULL);

  if (image->data != NULL)
    return crease_image_ref (image);
  return crease_image_compact_to_float (image);
}

/* RGB of pixel (x, y) of either kind, as floats. */
static inline void
get_rgb (const CreaseImage *image, int x, int y, float *r, float *g, float *b)
{
  if (image->data == NULL)
    {
      const guint8 *p = crease_image_compact_row (image, y) + 3 * (gsize) x;

      *r = p[0];
      *g = p[1];
      *b = p[2];
    }
  else
    {
      gsize n = crease_image_n_pixels (image), o = (gsize) y * image->width + x;

      *r = image->data[o];
      *g = image->data[n + o];
      *b = image->data[2 * n + o];
    }
}

/* GCC leaves these row loops scalar at -O2; clang (the fuzz build) vectorises them by
 * itself and knows no "optimize" attribute. */
#if defined(__GNUC__) && !defined(__clang__)
#define VECTORIZED __attribute__ ((optimize ("tree-vectorize")))
#else
#define VECTORIZED
#endif

/* Row @y of either kind from column @x0: @n pixels of R, G, B as floats. */
VECTORIZED static void
get_rgb_row (const CreaseImage *image, int x0, int y, int n, float *restrict r,
             float *restrict g, float *restrict b)
{
  if (image->data == NULL)
    {
      const guint8 *p = crease_image_compact_row (image, y) + 3 * (gsize) x0;

      for (int x = 0; x < n; x++, p += 3)
        {
          r[x] = p[0];
          g[x] = p[1];
          b[x] = p[2];
        }
    }
  else
    {
      gsize plane = crease_image_n_pixels (image), o = (gsize) y * image->width + x0;

      memcpy (r, image->data + o, n * sizeof (float));
      memcpy (g, image->data + plane + o, n * sizeof (float));
      memcpy (b, image->data + 2 * plane + o, n * sizeof (float));
    }
}

/* Y (and U, V) of @n pixels of RGB, in double as crease_image_luma() computes them;
 * vectorised, which -O2 does not do for a loop that converts. */
VECTORIZED static void
yuv_row (const float *restrict r, const float *restrict g, const float *restrict b, int n,
         float *restrict py, float *restrict pu, float *restrict pv)
{
  if (pu == NULL)
    {
      for (int x = 0; x < n; x++)
        py[x] = (float) crease_luma_of (r[x], g[x], b[x]);
      return;
    }
  for (int x = 0; x < n; x++)
    crease_yuv_of (r[x], g[x], b[x], py + x, pu + x, pv + x);
}

/* yuv_row() on a row of 8-bit RGB, without the float planes between: the same formula on
 * the same integers, so the same floats. */
VECTORIZED static void
yuv_row_compact (const guint8 *restrict p, int n, float *restrict py, float *restrict pu,
                 float *restrict pv)
{
  if (pu == NULL)
    {
      for (int x = 0; x < n; x++)
        py[x] = (float) crease_luma_of (p[3 * x], p[3 * x + 1], p[3 * x + 2]);
      return;
    }
  for (int x = 0; x < n; x++)
    crease_yuv_of (p[3 * x], p[3 * x + 1], p[3 * x + 2], py + x, pu + x, pv + x);
}

static void
crop_yuv_rows_compact (const CreaseImage *image, const CreaseRect *box, int y0, int y1,
                       CreaseImage *out)
{
  gboolean full = out->channels == 3;
  gsize plane = crease_image_n_pixels (out);

  for (int y = y0; y < y1; y++)
    {
      float *py = out->data + (gsize) y * box->width;

      yuv_row_compact (crease_image_compact_row (image, box->y + y) + 3 * (gsize) box->x,
                       box->width, py, full ? py + plane : NULL, full ? py + 2 * plane : NULL);
    }
}

static void
crop_yuv_rows_float (const CreaseImage *image, const CreaseRect *box, int y0, int y1,
                     CreaseImage *out)
{
  g_autofree float *rgb = g_new (float, 3 * (gsize) box->width);
  gboolean full = out->channels == 3;
  gsize plane = crease_image_n_pixels (out);

  for (int y = y0; y < y1; y++)
    {
      float *py = out->data + (gsize) y * box->width;

      get_rgb_row (image, box->x, box->y + y, box->width, rgb, rgb + box->width,
                   rgb + 2 * box->width);
      yuv_row (rgb, rgb + box->width, rgb + 2 * box->width, box->width, py,
               full ? py + plane : NULL, full ? py + 2 * plane : NULL);
    }
}

void
crease_image_crop_yuv_rows (const CreaseImage *image, const CreaseRect *box, int y0, int y1,
                            CreaseImage *out)
{
  if (image->data == NULL)
    crop_yuv_rows_compact (image, box, y0, y1, out);
  else
    crop_yuv_rows_float (image, box, y0, y1, out);
}

CreaseImage *
crease_image_crop_yuv (const CreaseImage *image, const CreaseRect *box, gboolean full)
{
  CreaseImage *out;

  g_return_val_if_fail (image != NULL && image->channels == 3 && box != NULL, NULL);
  g_return_val_if_fail (box->x >= 0 && box->y >= 0 && box->width > 0 && box->height > 0, NULL);
  g_return_val_if_fail (box->x + box->width <= image->width
                        && box->y + box->height <= image->height, NULL);

  out = crease_image_new_unset (box->width, box->height, full ? 3 : 1);
  crease_image_crop_yuv_rows (image, box, 0, box->height, out);
  return out;
}

/* A frame with a float patch over it, as rows of 8-bit RGB. */
typedef struct {
  const CreaseImage *frame, *patch;
  int x, y;
} Pasted;

static void
pack_pasted_row (const void *src, int y, guint8 *out)
{
  const Pasted *p = src;

  crease_image_get_row (p->frame, y, out);
  if (y >= p->y && y < p->y + p->patch->height)
    {
      g_autofree guint8 *row = g_malloc ((gsize) p->patch->width * 3);

      crease_image_get_row (p->patch, y - p->y, row);
      memcpy (out + 3 * (gsize) p->x, row, (gsize) p->patch->width * 3);
    }
}

static gboolean
patch_fits (const CreaseImage *frame, const CreaseImage *patch, int x, int y)
{
  return x >= 0 && y >= 0 && x + patch->width <= frame->width
         && y + patch->height <= frame->height;
}

GBytes *
crease_image_encode_pasted_drafted (const CreaseImage *frame, const CreaseImage *patch, int x,
                                    int y, const char *path, CreasePngDraft *draft,
                                    GError **error)
{
  Pasted pasted = { frame, patch, x, y };
  RowSource rows = { 0 };

  g_return_val_if_fail (frame != NULL && patch != NULL && path != NULL, NULL);
  g_return_val_if_fail (frame->channels == 3 && patch->channels == 3, NULL);
  g_return_val_if_fail (patch_fits (frame, patch, x, y), NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  rows = (RowSource) { frame->width, frame->height, &pasted, pack_pasted_row, 3 };
  if (!crease_png_draft_matches (draft, frame))
    draft = NULL;
  return crease_image_encode_rows_drafted (&rows, path, draft, y, y + patch->height, error);
}

GBytes *
crease_image_encode_pasted (const CreaseImage *frame, const CreaseImage *patch, int x, int y,
                            const char *path, GError **error)
{
  return crease_image_encode_pasted_drafted (frame, patch, x, y, path, NULL, error);
}

gboolean
crease_image_save_pasted (const CreaseImage *frame, const CreaseImage *patch, int x, int y,
                          const char *path, GError **error)
{
  g_autoptr (GBytes) bytes = crease_image_encode_pasted (frame, patch, x, y, path, error);
  gsize len = 0;
  const void *data;

  if (bytes == NULL)
    return FALSE;
  data = g_bytes_get_data (bytes, &len);
  return crease_file_write (path, data, len, error);
}

CreaseImage *
crease_image_paste (const CreaseImage *frame, const CreaseImage *patch, int x, int y)
{
  CreaseImage *out;

  g_return_val_if_fail (frame != NULL && patch != NULL, NULL);
  g_return_val_if_fail (patch_fits (frame, patch, x, y), NULL);

  if (patch->channels == 3)
    out = crease_image_copy (frame);
  else
    out = crease_image_new (frame->width, frame->height, 1);
  for (int c = 0; c < out->channels; c++)
    {
      const float *in = crease_image_plane (patch, c);
      float *o = crease_image_plane (out, c);

      for (int j = 0; j < patch->height; j++)
        memcpy (o + (gsize) (y + j) * out->width + x, in + (gsize) j * patch->width,
                (gsize) patch->width * sizeof (float));
    }
  return out;
}

CreaseImage *
crease_image_new_compact (int width, int height, const guint8 rgb[3])
{
  CreaseImage *out;

  g_return_val_if_fail (width > 0 && height > 0 && rgb != NULL, NULL);

  out = g_new0 (CreaseImage, 1);
  out->width = width;
  out->height = height;
  out->channels = 3;
  out->stride = (gsize) width * 3;
  out->bytes = g_malloc (out->stride * height);
  g_atomic_ref_count_init (&out->ref_count);
  for (int x = 0; x < width; x++)
    memcpy (out->bytes + 3 * (gsize) x, rgb, 3);
  for (int y = 1; y < height; y++)
    memcpy (out->bytes + (gsize) y * out->stride, out->bytes, out->stride);
  return out;
}

CreaseImage *
crease_image_crop_compact (const CreaseImage *image, const CreaseRect *box)
{
  CreaseImage *out;

  g_return_val_if_fail (image != NULL && image->channels == 3 && box != NULL, NULL);
  g_return_val_if_fail (box->x >= 0 && box->y >= 0 && box->width > 0 && box->height > 0, NULL);
  g_return_val_if_fail (box->x + box->width <= image->width
                        && box->y + box->height <= image->height, NULL);

  out = g_new0 (CreaseImage, 1);
  out->width = box->width;
  out->height = box->height;
  out->channels = 3;
  out->stride = (gsize) box->width * 3;
  out->bytes = g_malloc (out->stride * box->height);
  out->warning = g_strdup (image->warning);
  g_atomic_ref_count_init (&out->ref_count);
  for (int y = 0; y < box->height; y++)
    for (int x = 0; x < box->width; x++)
      {
        float r, g, b;
        guint8 *o = out->bytes + (gsize) y * out->stride + 3 * (gsize) x;

        get_rgb (image, box->x + x, box->y + y, &r, &g, &b);
        /* The floats of a photo are whole numbers in [0, 255]: this is exact. */
        o[0] = (guint8) r;
        o[1] = (guint8) g;
        o[2] = (guint8) b;
      }
  return out;
}
