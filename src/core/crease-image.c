/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Planar float images: gdk-pixbuf load/save, sRGB <-> Y,U,V (SPEC §4). */
#include "config.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>
#include <glib/gstdio.h>
#include <gdk-pixbuf/gdk-pixbuf.h>

#include "crease-error.h"
#include "crease-image.h"
#include "crease-image-private.h"
#include "crease-parallel.h"

#define KR 0.299
#define KG 0.587
#define KB 0.114

static CreaseImage *
image_try_new (int width, int height, int channels)
{
  CreaseImage *image;
  gsize n = (gsize) width * height * channels;
  float *data = g_try_new0 (float, n);

  if (data == NULL)
    return NULL;
  image = g_new0 (CreaseImage, 1);
  image->width = width;
  image->height = height;
  image->channels = channels;
  image->data = data;
  g_atomic_ref_count_init (&image->ref_count);
  return image;
}

CreaseImage *
crease_image_new (int width, int height, int channels)
{
  CreaseImage *image;

  g_return_val_if_fail (width > 0 && height > 0, NULL);
  g_return_val_if_fail (channels == 1 || channels == 3, NULL);

  image = g_new0 (CreaseImage, 1);
  image->width = width;
  image->height = height;
  image->channels = channels;
  image->data = crease_alloc_floats ((gsize) width * height * channels);
  g_atomic_ref_count_init (&image->ref_count);
  return image;
}

CreaseImage *
crease_image_copy (const CreaseImage *image)
{
  CreaseImage *copy;

  g_return_val_if_fail (image != NULL, NULL);

  copy = crease_image_new (image->width, image->height, image->channels);
  memcpy (copy->data, image->data,
          crease_image_n_pixels (image) * image->channels * sizeof (float));
  return copy;
}

CreaseImage *
crease_image_ref (CreaseImage *image)
{
  g_return_val_if_fail (image != NULL, NULL);

  g_atomic_ref_count_inc (&image->ref_count);
  return image;
}

void
crease_image_unref (CreaseImage *image)
{
  g_return_if_fail (image != NULL);

  if (g_atomic_ref_count_dec (&image->ref_count))
    {
      g_free (image->data);
      g_free (image);
    }
}

float *
crease_image_plane (const CreaseImage *image, int channel)
{
  g_return_val_if_fail (image != NULL, NULL);
  g_return_val_if_fail (channel >= 0 && channel < image->channels, NULL);

  return image->data + (gsize) channel * image->width * image->height;
}

gsize
crease_image_n_pixels (const CreaseImage *image)
{
  g_return_val_if_fail (image != NULL, 0);

  return (gsize) image->width * image->height;
}

static inline guint8
to_byte (double v)
{
  if (!(v > 0.0))     /* also NaN */
    return 0;
  if (v >= 255.0)
    return 255;
  return (guint8) (v + 0.5);
}

/* ---- file structure checks: the loaders of gdk-pixbuf accept some cut files ---- */

static gsize
be16 (const guint8 *p)
{
  return ((gsize) p[0] << 8) | p[1];
}

static gsize
be32 (const guint8 *p)
{
  return ((gsize) p[0] << 24) | ((gsize) p[1] << 16) | ((gsize) p[2] << 8) | p[3];
}

/* Walks the JPEG markers and entropy-coded segments up to EOI. gdk-pixbuf fills a cut
 * JPEG with grey and only warns, so the end-of-image marker is the reliable test. */
static gboolean
jpeg_is_complete (const guint8 *d, gsize len)
{
  gsize i = 2;

  if (len < 4 || d[0] != 0xFF || d[1] != 0xD8)
    return FALSE;
  while (i + 1 < len)
    {
      guint8 m;

      if (d[i] != 0xFF)
        return FALSE;
      while (i < len && d[i] == 0xFF)     /* fill bytes */
        i++;
      if (i >= len)
        return FALSE;
      m = d[i++];
      if (m == 0xD9)
        return TRUE;
      if (m == 0x01 || (m >= 0xD0 && m <= 0xD7))
        continue;
      if (i + 2 > len || be16 (d + i) < 2)
        return FALSE;
      i += be16 (d + i);
      if (i > len)
        return FALSE;
      if (m != 0xDA)
        continue;
      /* Entropy-coded data runs to the next marker that is not a stuffed zero or RSTn. */
      for (;;)
        {
          const guint8 *ff = memchr (d + i, 0xFF, len - i);

          if (ff == NULL)
            return FALSE;
          i = ff - d;
          if (i + 1 >= len)
            return FALSE;
          if (d[i + 1] == 0x00 || (d[i + 1] >= 0xD0 && d[i + 1] <= 0xD7))
            i += 2;
          else if (d[i + 1] == 0xFF)
            i++;
          else
            break;
        }
    }
  return FALSE;
}

/* The incremental PNG loader also accepts a cut file: require the chunks up to IEND. */
static gboolean
png_is_complete (const guint8 *d, gsize len)
{
  gsize i = 8;

  while (i + 12 <= len)
    {
      gsize n = be32 (d + i);

      if (n > len - i - 12)
        return FALSE;
      if (memcmp (d + i + 4, "IEND", 4) == 0)
        return TRUE;
      i += 12 + n;
    }
  return FALSE;
}

/* Tells a missing or unreadable file (CREASE_ERROR_IO) from one that is no image. */
static gboolean
check_readable (const char *path, const char *name, GError **error)
{
  GStatBuf st;
  int fd = g_open (path, O_RDONLY, 0);
  int saved = errno;

  if (fd >= 0 && fstat (fd, &st) == 0 && S_ISDIR (st.st_mode))
    saved = EISDIR;
  else if (fd >= 0)
    saved = 0;
  if (fd >= 0)
    g_close (fd, NULL);
  if (saved == 0)
    return TRUE;
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, "Cannot read image %s: %s", name,
               g_strerror (saved));
  return FALSE;
}

GdkPixbuf *
crease_image_load_pixbuf (const char *path, gboolean *is_png, GError **error)
{
  g_autoptr (GdkPixbufLoader) loader = NULL;
  g_autofree char *contents = NULL;
  g_autofree char *name = g_filename_display_name (path);
  g_autoptr (GError) local = NULL;
  GdkPixbufFormat *format;
  g_autofree char *fmt = NULL;
  GdkPixbuf *pixbuf;
  gsize len;
  int width = 0, height = 0;

  if (!check_readable (path, name, error))
    return NULL;
  format = gdk_pixbuf_get_file_info (path, &width, &height);
  if (format == NULL || width <= 0 || height <= 0)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   "%s is not an image this program can read (or its header is damaged): "
                   "save it as PNG or JPEG", name);
      return NULL;
    }
  if ((gint64) width * height > CREASE_MAX_PIXELS)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_TOO_LARGE,
                   "%s is %d × %d pixels (%.1f megapixels), over the limit of %.0f "
                   "megapixels: scale it down first", name, width, height,
                   (double) width * height / 1e6, CREASE_MAX_PIXELS / 1e6);
      return NULL;
    }
  /* Read only now, so that a huge file that is no image is never read whole. */
  if (!g_file_get_contents (path, &contents, &len, &local))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, "Cannot read image %s: %s",
                   name, local->message);
      return NULL;
    }

  fmt = gdk_pixbuf_format_get_name (format);
  if ((g_strcmp0 (fmt, "jpeg") == 0 && !jpeg_is_complete ((guint8 *) contents, len)) ||
      (g_strcmp0 (fmt, "png") == 0 && !png_is_complete ((guint8 *) contents, len)))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   "%s is cut short or corrupt (its end-of-image marker is missing): "
                   "re-export or re-download it", name);
      return NULL;
    }

  loader = gdk_pixbuf_loader_new_with_type (fmt, NULL);
  if (loader == NULL ||
      !gdk_pixbuf_loader_write (loader, (const guchar *) contents, len, &local) ||
      !gdk_pixbuf_loader_close (loader, &local) ||
      gdk_pixbuf_loader_get_pixbuf (loader) == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   "%s is corrupt (%s): re-export or re-download it", name,
                   local ? local->message : "the decoder gave no image");
      return NULL;
    }
  pixbuf = gdk_pixbuf_loader_get_pixbuf (loader);
  if (gdk_pixbuf_get_bits_per_sample (pixbuf) != 8 ||
      gdk_pixbuf_get_colorspace (pixbuf) != GDK_COLORSPACE_RGB)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   "%s decodes to an unsupported pixel layout: save it as 8-bit RGB", name);
      return NULL;
    }
  if (is_png != NULL)
    *is_png = g_strcmp0 (fmt, "png") == 0;
  /* SPEC is silent on EXIF orientation; we apply it, as every viewer does, so that the
   * landmarks a user places are on the upright face. */
  return gdk_pixbuf_apply_embedded_orientation (pixbuf);
}

CreaseImage *
crease_image_load (const char *path, GError **error)
{
  g_autoptr (GdkPixbuf) pixbuf = NULL;
  CreaseImage *image;
  const guint8 *pixels;
  float *r, *g, *b;
  int width, height, stride, nc;

  g_return_val_if_fail (path != NULL, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  pixbuf = crease_image_load_pixbuf (path, NULL, error);
  if (pixbuf == NULL)
    return NULL;

  width = gdk_pixbuf_get_width (pixbuf);
  height = gdk_pixbuf_get_height (pixbuf);
  stride = gdk_pixbuf_get_rowstride (pixbuf);
  nc = gdk_pixbuf_get_n_channels (pixbuf);
  pixels = gdk_pixbuf_read_pixels (pixbuf);
  image = image_try_new (width, height, 3);
  if (image == NULL)
    {
      g_autofree char *name = g_filename_display_name (path);

      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   "Not enough memory to hold %s (%d × %d pixels)", name, width, height);
      return NULL;
    }
  r = crease_image_plane (image, 0);
  g = crease_image_plane (image, 1);
  b = crease_image_plane (image, 2);
  for (int y = 0; y < height; y++)
    {
      const guint8 *row = pixels + (gsize) y * stride;
      gsize o = (gsize) y * width;

      for (int x = 0; x < width; x++, row += nc)
        {
          r[o + x] = row[0];
          g[o + x] = row[1];
          b[o + x] = row[2];
        }
    }
  return image;
}

/* Row @y of an image (1 or 3 channels) as 8-bit RGB, rounded and clamped. */
static void
pack_image_row (const void *src, int y, guint8 *out)
{
  const CreaseImage *image = src;
  gsize o = (gsize) y * image->width;
  const float *c0 = crease_image_plane (image, 0) + o;
  const float *c1 = image->channels == 3 ? crease_image_plane (image, 1) + o : c0;
  const float *c2 = image->channels == 3 ? crease_image_plane (image, 2) + o : c0;

  for (int x = 0; x < image->width; x++, out += 3)
    {
      out[0] = to_byte (c0[x]);
      out[1] = to_byte (c1[x]);
      out[2] = to_byte (c2[x]);
    }
}

static void
pack_all (const RowSource *rows, guint8 *out, gsize stride)
{
  for (int y = 0; y < rows->height; y++)
    rows->pack (rows->src, y, out + (gsize) y * stride);
}

GBytes *
crease_image_to_rgb8 (const CreaseImage *image)
{
  RowSource rows = { 0 };
  gsize size;
  guint8 *out;

  g_return_val_if_fail (image != NULL, NULL);

  rows = (RowSource) { image->width, image->height, image, pack_image_row };
  size = crease_image_n_pixels (image) * 3;
  out = g_malloc (size);
  pack_all (&rows, out, (gsize) image->width * 3);
  return g_bytes_new_take (out, size);
}

static gboolean
write_atomically (const char *path, const guint8 *data, gsize len, GError **error)
{
  g_autoptr (GError) local = NULL;

  if (!g_file_set_contents (path, (const char *) data, len, &local))
    {
      g_autofree char *name = g_filename_display_name (path);

      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, "Cannot write %s: %s", name,
                   local->message);
      return FALSE;
    }
  return TRUE;
}

gboolean
crease_image_save_png (const RowSource *rows, const char *path, GError **error)
{
  g_autoptr (GByteArray) png = NULL;
  g_autoptr (GError) local = NULL;

  png = crease_png_encode (rows, &local);
  if (png == NULL)
    {
      g_autofree char *name = g_filename_display_name (path);

      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED, "Cannot encode %s: %s", name,
                   local->message);
      return FALSE;
    }
  return write_atomically (path, png->data, png->len, error);
}

static gboolean
save_jpeg (const RowSource *rows, const char *path, GError **error)
{
  g_autofree char *name = g_filename_display_name (path);
  g_autoptr (GdkPixbuf) pixbuf = NULL;
  g_autofree char *buffer = NULL;
  g_autoptr (GError) local = NULL;
  gsize size = 0;

  pixbuf = gdk_pixbuf_new (GDK_COLORSPACE_RGB, FALSE, 8, rows->width, rows->height);
  if (pixbuf == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   "Not enough memory to save %s (%d × %d pixels)", name, rows->width,
                   rows->height);
      return FALSE;
    }
  pack_all (rows, gdk_pixbuf_get_pixels (pixbuf), gdk_pixbuf_get_rowstride (pixbuf));
  if (!gdk_pixbuf_save_to_buffer (pixbuf, &buffer, &size, "jpeg", &local,
                                  "quality", "95", NULL))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT, "Cannot encode %s: %s",
                   name, local->message);
      return FALSE;
    }
  return write_atomically (path, (const guint8 *) buffer, size, error);
}

gboolean
crease_image_save (const CreaseImage *image, const char *path, GError **error)
{
  g_autofree char *lower = NULL;
  RowSource rows = { 0 };

  g_return_val_if_fail (image != NULL, FALSE);
  g_return_val_if_fail (path != NULL, FALSE);
  g_return_val_if_fail (error == NULL || *error == NULL, FALSE);

  rows = (RowSource) { image->width, image->height, image, pack_image_row };
  lower = g_ascii_strdown (path, -1);
  if (g_str_has_suffix (lower, ".png"))
    return crease_image_save_png (&rows, path, error);
  if (g_str_has_suffix (lower, ".jpg") || g_str_has_suffix (lower, ".jpeg"))
    return save_jpeg (&rows, path, error);
  {
    g_autofree char *name = g_filename_display_name (path);

    g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                 "Cannot save %s: the name must end in .png, .jpg or .jpeg", name);
    return FALSE;
  }
}

CreaseImage *
crease_image_rgb_to_yuv (const CreaseImage *rgb)
{
  CreaseImage *yuv;
  const float *r, *g, *b;
  float *py, *pu, *pv;
  gsize n;

  g_return_val_if_fail (rgb != NULL && rgb->channels == 3, NULL);

  yuv = crease_image_new (rgb->width, rgb->height, 3);
  n = crease_image_n_pixels (rgb);
  r = crease_image_plane (rgb, 0);
  g = crease_image_plane (rgb, 1);
  b = crease_image_plane (rgb, 2);
  py = crease_image_plane (yuv, 0);
  pu = crease_image_plane (yuv, 1);
  pv = crease_image_plane (yuv, 2);
  for (gsize i = 0; i < n; i++)
    {
      double y = KR * r[i] + KG * g[i] + KB * b[i];

      py[i] = y;
      pu[i] = b[i] - y;
      pv[i] = r[i] - y;
    }
  return yuv;
}

CreaseImage *
crease_image_luma (const CreaseImage *rgb)
{
  CreaseImage *luma;
  const float *r, *g, *b;
  float *py;
  gsize n;

  g_return_val_if_fail (rgb != NULL && rgb->channels == 3, NULL);

  luma = crease_image_new (rgb->width, rgb->height, 1);
  n = crease_image_n_pixels (rgb);
  r = crease_image_plane (rgb, 0);
  g = crease_image_plane (rgb, 1);
  b = crease_image_plane (rgb, 2);
  py = crease_image_plane (luma, 0);
  for (gsize i = 0; i < n; i++)
    py[i] = KR * r[i] + KG * g[i] + KB * b[i];
  return luma;
}

/* SPEC §4 for one pixel: "rounded to nearest" with halves up (values are clamped >= 0). */
static inline void
yuv_pixel_to_rgb (float y, float u, float v, float *r, float *g, float *b)
{
  double vr = (double) y + v;
  double vb = (double) y + u;
  double vg = (y - KR * vr - KB * vb) / KG;

  *r = to_byte (vr);
  *g = to_byte (vg);
  *b = to_byte (vb);
}

typedef struct {
  const CreaseImage *y, *yuv;
  CreaseImage *rgb;
  gsize start, end;
} RgbJob;

static gpointer
rgb_job (gpointer data)
{
  const RgbJob *job = data;
  const float *py = crease_image_plane (job->y, 0);
  const float *pu = crease_image_plane (job->yuv, 1), *pv = crease_image_plane (job->yuv, 2);
  float *r = crease_image_plane (job->rgb, 0), *g = crease_image_plane (job->rgb, 1);
  float *b = crease_image_plane (job->rgb, 2);

  for (gsize i = job->start; i < job->end; i++)
    yuv_pixel_to_rgb (py[i], pu[i], pv[i], &r[i], &g[i], &b[i]);
  return NULL;
}

CreaseImage *
crease_image_yuv_to_rgb (const CreaseImage *y, const CreaseImage *yuv)
{
  RgbJob jobs[2];
  gsize n;

  g_return_val_if_fail (y != NULL && y->channels == 1, NULL);
  g_return_val_if_fail (yuv != NULL && yuv->channels == 3, NULL);
  g_return_val_if_fail (y->width == yuv->width && y->height == yuv->height, NULL);

  n = crease_image_n_pixels (y);
  jobs[0] = (RgbJob) { y, yuv, crease_image_new (y->width, y->height, 3), 0, n / 2 };
  jobs[1] = jobs[0];
  jobs[1].start = n / 2;
  jobs[1].end = n;
  if (crease_use_two_threads (n))
    crease_run_halves (rgb_job, &jobs[0], &jobs[1]);
  else
    {
      rgb_job (&jobs[0]);
      rgb_job (&jobs[1]);
    }
  return jobs[0].rgb;
}

void
crease_image_yuv_to_rgb_at (const CreaseImage *y, const CreaseImage *yuv,
                            const guint32 *pixels, gsize n_pixels, CreaseImage *rgb)
{
  const float *py, *pu, *pv;
  float *r, *g, *b;

  g_return_if_fail (y != NULL && y->channels == 1 && (pixels != NULL || n_pixels == 0));
  g_return_if_fail (yuv != NULL && yuv->channels == 3 && rgb != NULL && rgb->channels == 3);
  g_return_if_fail (y->width == yuv->width && y->height == yuv->height);
  g_return_if_fail (rgb->width == y->width && rgb->height == y->height);

  py = crease_image_plane (y, 0);
  pu = crease_image_plane (yuv, 1);
  pv = crease_image_plane (yuv, 2);
  r = crease_image_plane (rgb, 0);
  g = crease_image_plane (rgb, 1);
  b = crease_image_plane (rgb, 2);
  for (gsize k = 0; k < n_pixels; k++)
    {
      guint32 i = pixels[k];
      yuv_pixel_to_rgb (py[i], pu[i], pv[i], &r[i], &g[i], &b[i]);
    }
}
