/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Planar float images: gdk-pixbuf load/save, sRGB <-> Y,U,V (doc/algorithm.md §4). */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <math.h>
#include <string.h>
#include <gdk-pixbuf/gdk-pixbuf.h>

#include "crease-error.h"
#include "crease-file.h"
#include "crease-image.h"
#include "crease-image-private.h"
#include "crease-parallel.h"
#include "crease-tsan.h"

/* Four pixels at a time where the processor has AVX2, chosen at run time. */
#if defined(__x86_64__) && defined(__GNUC__)
#define RGB_AVX2 1
#include <immintrin.h>
#endif

gboolean
crease_rect_equal (const CreaseRect *a, const CreaseRect *b)
{
  return a->x == b->x && a->y == b->y && a->width == b->width && a->height == b->height;
}

static CreaseImage *
image_new (int width, int height, int channels, gboolean zeroed)
{
  CreaseImage *image;
  gsize n;

  g_return_val_if_fail (width > 0 && height > 0, NULL);
  g_return_val_if_fail (channels == 1 || channels == 3, NULL);

  image = g_new0 (CreaseImage, 1);
  image->width = width;
  image->height = height;
  image->channels = channels;
  n = (gsize) width * height * channels;
  image->data = zeroed ? crease_alloc_floats (n) : crease_alloc_floats_unset (n);
  g_atomic_ref_count_init (&image->ref_count);
  return image;
}

CreaseImage *
crease_image_new (int width, int height, int channels)
{
  return image_new (width, height, channels, TRUE);
}

CreaseImage *
crease_image_new_unset (int width, int height, int channels)
{
  return image_new (width, height, channels, FALSE);
}

CreaseImage *
crease_image_copy (const CreaseImage *image)
{
  CreaseImage *copy;

  g_return_val_if_fail (image != NULL, NULL);

  if (image->data == NULL)
    return crease_image_compact_to_float (image);
  copy = crease_image_new (image->width, image->height, image->channels);
  memcpy (copy->data, image->data,
          crease_image_n_pixels (image) * image->channels * sizeof (float));
  copy->warning = g_strdup (image->warning);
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

  /* The count runs inside libglib: what each holder did comes before the free. */
  crease_tsan_release (image);
  if (g_atomic_ref_count_dec (&image->ref_count))
    {
      crease_tsan_acquire (image);
      g_free (image->data);
      g_free (image->warning);
      if (image->owner)
        g_object_unref (image->owner);
      else
        g_free (image->bytes);
      g_free (image);
    }
}

float *
crease_image_plane (const CreaseImage *image, int channel)
{
  g_return_val_if_fail (image != NULL, NULL);
  g_return_val_if_fail (image->data != NULL, NULL);   /* a compact image has no planes */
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

/* Row @y of an image (1 or 3 channels) as 8-bit RGB, rounded and clamped. */
static void
pack_image_row (const void *src, int y, guint8 *out)
{
  const CreaseImage *image = src;
  gsize o;

  if (image->data == NULL)
    {
      memcpy (out, crease_image_compact_row (image, y), (gsize) image->width * 3);
      return;
    }
  o = (gsize) y * image->width;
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

  rows = (RowSource) { image->width, image->height, image, pack_image_row, 3 };
  size = crease_image_n_pixels (image) * 3;
  out = g_malloc (size);
  pack_all (&rows, out, (gsize) image->width * 3);
  return g_bytes_new_take (out, size);
}

static GBytes *
encode_png (const RowSource *rows, const char *path, CreasePngDraft *draft, int y0, int y1,
            GError **error)
{
  g_autoptr (GError) local = NULL;
  GByteArray *png = draft ? crease_png_encode_drafted (rows, draft, y0, y1, &local)
                          : crease_png_encode (rows, &local);

  if (png == NULL)
    {
      g_autofree char *name = g_filename_display_name (path);

      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED, _("Cannot encode %s: %s"), name,
                   local->message);
      return NULL;
    }
  return g_byte_array_free_to_bytes (png);
}

gboolean
crease_image_save_png (const RowSource *rows, const char *path, GError **error)
{
  g_autoptr (GBytes) png = encode_png (rows, path, NULL, 0, 0, error);
  gsize len = 0;
  const guint8 *data;

  if (png == NULL)
    return FALSE;
  data = g_bytes_get_data (png, &len);
  return crease_file_write (path, data, len, error);
}

static GBytes *
encode_jpeg (const RowSource *rows, const char *path, GError **error)
{
  g_autofree char *name = g_filename_display_name (path);
  g_autoptr (GdkPixbuf) pixbuf = NULL;
  char *buffer = NULL;
  g_autoptr (GError) local = NULL;
  gsize size = 0;

  pixbuf = gdk_pixbuf_new (GDK_COLORSPACE_RGB, FALSE, 8, rows->width, rows->height);
  if (pixbuf == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   _("Not enough memory to save %s (%d × %d pixels)"), name, rows->width,
                   rows->height);
      return NULL;
    }
  pack_all (rows, gdk_pixbuf_get_pixels (pixbuf), gdk_pixbuf_get_rowstride (pixbuf));
  if (!gdk_pixbuf_save_to_buffer (pixbuf, &buffer, &size, "jpeg", &local,
                                  "quality", "95", NULL))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT, _("Cannot encode %s: %s"),
                   name, local->message);
      return NULL;
    }
  return g_bytes_new_take (buffer, size);
}

gboolean
crease_image_check_save_name (const char *path, gboolean *is_png, GError **error)
{
  g_autofree char *lower = g_ascii_strdown (path, -1);
  g_autofree char *name = NULL;

  if (g_str_has_suffix (lower, ".png") || g_str_has_suffix (lower, ".jpg")
      || g_str_has_suffix (lower, ".jpeg"))
    {
      if (is_png != NULL)
        *is_png = g_str_has_suffix (lower, ".png");
      return TRUE;
    }
  name = g_filename_display_name (path);
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
               _("Cannot save %s: the name must end in .png, .jpg or .jpeg"), name);
  return FALSE;
}

GBytes *
crease_image_encode (const CreaseImage *image, const char *path, GError **error)
{
  RowSource rows = { 0 };

  g_return_val_if_fail (image != NULL, NULL);
  g_return_val_if_fail (path != NULL, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  rows = (RowSource) { image->width, image->height, image, pack_image_row, 3 };
  return crease_image_encode_rows (&rows, path, error);
}

GBytes *
crease_image_encode_rows_drafted (const RowSource *rows, const char *path,
                                  CreasePngDraft *draft, int y0, int y1, GError **error)
{
  gboolean is_png = FALSE;

  if (!crease_image_check_save_name (path, &is_png, error))
    return NULL;
  return is_png ? encode_png (rows, path, draft, y0, y1, error)
                : encode_jpeg (rows, path, error);
}

GBytes *
crease_image_encode_rows (const RowSource *rows, const char *path, GError **error)
{
  return crease_image_encode_rows_drafted (rows, path, NULL, 0, 0, error);
}

void
crease_image_get_row (const CreaseImage *image, int y, guint8 *out)
{
  g_return_if_fail (image != NULL && y >= 0 && y < image->height);

  pack_image_row (image, y, out);
}

gboolean
crease_image_save (const CreaseImage *image, const char *path, GError **error)
{
  g_autoptr (GBytes) bytes = crease_image_encode (image, path, error);
  gsize len = 0;
  const guint8 *data;

  if (bytes == NULL)
    return FALSE;
  data = g_bytes_get_data (bytes, &len);
  return crease_file_write (path, data, len, error);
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
    crease_yuv_of (r[i], g[i], b[i], py + i, pu + i, pv + i);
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
    py[i] = (float) crease_luma_of (r[i], g[i], b[i]);
  return luma;
}

/* doc/algorithm.md §4 for one pixel: "rounded to nearest", halves up (values are clamped >= 0). */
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

/* Below this Y of the target, its colour is too dark to scale: the change blends into
 * the luma-only one (doc/algorithm.md §4), which is defined at 0. */
#define CHROMA_DARK 8.0

/* Rounds @c to 8 bits as near its chromaticity as the bytes allow: of the 8 corners of
 * the unit cube around it, the one of least chromaticity error whose Y is within 0.75 of
 * @y. Rounding each channel to nearest alone shifts the chromaticity of a dark pixel
 * by ~0.001, the size of the change that keeping it is for. */
typedef double Pair __attribute__ ((vector_size (16)));

static inline void
round_keeping_chroma (const double c[3], double y, float *r, float *g, float *b)
{
  double lo[3], s = c[0] + c[1] + c[2], best = G_MAXDOUBLE;
  int pick = -1;

  for (int i = 0; i < 3; i++)
    lo[i] = floor (CLAMP (c[i], 0.0, 255.0));
  /* Without branches on the corners (which corner wins depends on the pixel), two corners
   * at a time, R's low and high, in one vector: the same operations, so the same bytes. */
  if (s > 0)
    {
      double a0 = c[0] / s, a1 = c[1] / s, e[8];
      gboolean ok[8];
      Pair q0 = { MIN (255.0, lo[0]), MIN (255.0, lo[0] + 1) };

      for (int k = 0; k < 8; k += 2)
        {
          double q1 = MIN (255.0, lo[1] + ((k >> 1) & 1)), q2 = MIN (255.0, lo[2] + ((k >> 2) & 1));
          Pair qs = q0 + q1 + q2, qy = KR * q0 + KG * q1 + KB * q2;
          Pair e0 = q0 / qs - a0, e1 = q1 / qs - a1, ee = e0 * e0 + e1 * e1;

          for (int j = 0; j < 2; j++)
            {
              e[k + j] = ee[j];
              ok[k + j] = !(qs[j] <= 0 || fabs (qy[j] - y) > 0.75);
            }
        }
      for (int k = 0; k < 8; k++)
        {
          gboolean better = ok[k] && e[k] < best;

          best = better ? e[k] : best;
          pick = better ? k : pick;
        }
    }
  if (pick < 0)
    {
      *r = to_byte (c[0]);
      *g = to_byte (c[1]);
      *b = to_byte (c[2]);
      return;
    }
  *r = MIN (255.0, lo[0] + (pick & 1));
  *g = MIN (255.0, lo[1] + ((pick >> 1) & 1));
  *b = MIN (255.0, lo[2] + ((pick >> 2) & 1));
}

/* The target's colour (@y0, @u, @v) brought to luma @y keeping its chromaticity: RGB
 * scaled by y / y0. A channel that would pass 255 is moved towards grey just enough,
 * which keeps Y (a grey of Y = y has Y = y) at a little loss of saturation. */
static inline void
yuv_pixel_to_rgb_chroma (float y, float y0, float u, float v, float *r, float *g, float *b)
{
  double r0 = (double) y0 + v, b0 = (double) y0 + u;
  double g0 = (y0 - KR * r0 - KB * b0) / KG;
  double ra = (double) y + v, ba = (double) y + u;
  double ga = (y - KR * ra - KB * ba) / KG;
  double w = y0 > 0 ? MIN (1.0, y0 / CHROMA_DARK) : 0.0;
  double k = y0 > 0 ? y / (double) y0 : 1.0;
  double c[3] = { w * r0 * k + (1 - w) * ra, w * g0 * k + (1 - w) * ga,
                  w * b0 * k + (1 - w) * ba };
  double top = MAX (c[0], MAX (c[1], c[2]));

  if (y == y0)
    {
      yuv_pixel_to_rgb (y, u, v, r, g, b);
      return;
    }
  if (top > 255.0)
    {
      double t = y < 255.0 ? (255.0 - y) / (top - y) : 0.0;
      for (int i = 0; i < 3; i++)
        c[i] = y + (c[i] - y) * t;
    }
  round_keeping_chroma (c, y, r, g, b);
}

typedef struct {
  const CreaseImage *y, *yuv;
  CreaseImage *rgb;
  gboolean keep_chroma;
  gboolean avx2;
} RgbJob;

#ifdef RGB_AVX2
/* to_byte() of four doubles: 0 for v <= 0 or NaN, 255 from 255, else v + 0.5 truncated. */
__attribute__ ((target ("avx2"))) static inline __m128
to_bytes4 (__m256d v)
{
  __m256d t = _mm256_round_pd (_mm256_add_pd (v, _mm256_set1_pd (0.5)),
                               _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);

  t = _mm256_blendv_pd (t, _mm256_set1_pd (255.0), _mm256_cmp_pd (v, _mm256_set1_pd (255.0), _CMP_GE_OQ));
  t = _mm256_and_pd (t, _mm256_cmp_pd (v, _mm256_setzero_pd (), _CMP_GT_OQ));
  return _mm256_cvtpd_ps (t);
}

/* yuv_pixel_to_rgb() on the pixels [@i, @end), four at a time: the same double sums,
 * products and quotient in the same order, nothing fused, so the same bytes. Returns
 * where it stopped. */
__attribute__ ((target ("avx2"))) static gsize
rgb_avx2 (const float *py, const float *pu, const float *pv, float *r, float *g, float *b,
          gsize i, gsize end)
{
  __m256d kr = _mm256_set1_pd (KR), kg = _mm256_set1_pd (KG), kb = _mm256_set1_pd (KB);

  for (; i + 4 <= end; i += 4)
    {
      __m256d y = _mm256_cvtps_pd (_mm_loadu_ps (py + i));
      __m256d vr = _mm256_add_pd (y, _mm256_cvtps_pd (_mm_loadu_ps (pv + i)));
      __m256d vb = _mm256_add_pd (y, _mm256_cvtps_pd (_mm_loadu_ps (pu + i)));
      __m256d vg = _mm256_div_pd (_mm256_sub_pd (_mm256_sub_pd (y, _mm256_mul_pd (kr, vr)),
                                                 _mm256_mul_pd (kb, vb)), kg);

      _mm_storeu_ps (r + i, to_bytes4 (vr));
      _mm_storeu_ps (g + i, to_bytes4 (vg));
      _mm_storeu_ps (b + i, to_bytes4 (vb));
    }
  return i;
}
#endif

static void
rgb_job (guint index, guint n_jobs, gpointer data)
{
  const RgbJob *job = data;
  gsize n = crease_image_n_pixels (job->rgb);
  gsize start = n * index / n_jobs, end = n * (index + 1) / n_jobs;
  const float *py = crease_image_plane (job->y, 0);
  const float *pu = crease_image_plane (job->yuv, 1), *pv = crease_image_plane (job->yuv, 2);
  float *r = crease_image_plane (job->rgb, 0), *g = crease_image_plane (job->rgb, 1);
  float *b = crease_image_plane (job->rgb, 2);

  const float *p0 = crease_image_plane (job->yuv, 0);

  if (job->keep_chroma)
    for (gsize i = start; i < end; i++)
      yuv_pixel_to_rgb_chroma (py[i], p0[i], pu[i], pv[i], &r[i], &g[i], &b[i]);
  else
    {
#ifdef RGB_AVX2
      if (job->avx2)
        start = rgb_avx2 (py, pu, pv, r, g, b, start, end);
#endif
      for (gsize i = start; i < end; i++)
        yuv_pixel_to_rgb (py[i], pu[i], pv[i], &r[i], &g[i], &b[i]);
    }
}

CreaseImage *
crease_image_yuv_to_rgb (const CreaseImage *y, const CreaseImage *yuv)
{
  return crease_image_yuv_to_rgb_full (y, yuv, FALSE);
}

/* @y's plane 0 as Y; @y may be @yuv itself. */
static void
rgb_into (const CreaseImage *y, const CreaseImage *yuv, gboolean keep_chroma, CreaseImage *rgb)
{
  RgbJob job = { y, yuv, rgb, keep_chroma, FALSE };

#ifdef RGB_AVX2
  /* CREASE_FOLDS_LANES=4 keeps the scalar loop, so that the tests check both. */
  job.avx2 = __builtin_cpu_supports ("avx2") && g_strcmp0 (g_getenv ("CREASE_FOLDS_LANES"), "4") != 0;
#endif
  crease_parallel_for (crease_parallel_chunks (crease_image_n_pixels (rgb)), rgb_job, &job);
}

CreaseImage *
crease_image_yuv_to_rgb_full (const CreaseImage *y, const CreaseImage *yuv,
                              gboolean keep_chroma)
{
  CreaseImage *rgb;

  g_return_val_if_fail (y != NULL && y->channels == 1, NULL);
  g_return_val_if_fail (yuv != NULL && yuv->channels == 3, NULL);
  g_return_val_if_fail (y->width == yuv->width && y->height == yuv->height, NULL);

  rgb = crease_image_new_unset (y->width, y->height, 3);
  rgb_into (y, yuv, keep_chroma, rgb);
  return rgb;
}

void
crease_image_yuv_own_to_rgb_into (const CreaseImage *yuv, CreaseImage *rgb)
{
  g_return_if_fail (yuv != NULL && yuv->channels == 3);
  g_return_if_fail (rgb != NULL && rgb->channels == 3);
  g_return_if_fail (rgb->width == yuv->width && rgb->height == yuv->height);

  rgb_into (yuv, yuv, FALSE, rgb);
}

void
crease_image_yuv_to_rgb_at (const CreaseImage *y, const CreaseImage *yuv,
                            const guint32 *pixels, gsize n_pixels, CreaseImage *rgb)
{
  crease_image_yuv_to_rgb_full_at (y, yuv, pixels, n_pixels, FALSE, rgb);
}

typedef struct {
  const CreaseImage *y, *yuv;
  const guint32 *pixels;
  gsize n_pixels;
  gboolean keep_chroma;
  CreaseImage *rgb;
} RgbAtJob;

static void
rgb_at_job (guint index, guint n_jobs, gpointer data)
{
  const RgbAtJob *job = data;
  gsize start = job->n_pixels * index / n_jobs, end = job->n_pixels * (index + 1) / n_jobs;
  const float *py = crease_image_plane (job->y, 0), *p0 = crease_image_plane (job->yuv, 0);
  const float *pu = crease_image_plane (job->yuv, 1), *pv = crease_image_plane (job->yuv, 2);
  float *r = crease_image_plane (job->rgb, 0), *g = crease_image_plane (job->rgb, 1);
  float *b = crease_image_plane (job->rgb, 2);

  for (gsize k = start; k < end; k++)
    {
      guint32 i = job->pixels[k];

      if (job->keep_chroma)
        yuv_pixel_to_rgb_chroma (py[i], p0[i], pu[i], pv[i], &r[i], &g[i], &b[i]);
      else
        yuv_pixel_to_rgb (py[i], pu[i], pv[i], &r[i], &g[i], &b[i]);
    }
}

/* A list this long is split between the threads: the chroma rule costs ~80 ns a pixel,
 * so a painted region's 40 000 pixels take 3 ms on one. */
#define PARALLEL_AT_PIXELS 8192

void
crease_image_yuv_to_rgb_full_at (const CreaseImage *y, const CreaseImage *yuv,
                                 const guint32 *pixels, gsize n_pixels,
                                 gboolean keep_chroma, CreaseImage *rgb)
{
  RgbAtJob job = { y, yuv, pixels, n_pixels, keep_chroma, rgb };

  g_return_if_fail (y != NULL && y->channels == 1 && (pixels != NULL || n_pixels == 0));
  g_return_if_fail (yuv != NULL && yuv->channels == 3 && rgb != NULL && rgb->channels == 3);
  g_return_if_fail (y->width == yuv->width && y->height == yuv->height);
  g_return_if_fail (rgb->width == y->width && rgb->height == y->height);

  crease_parallel_for (n_pixels >= PARALLEL_AT_PIXELS ? crease_parallel_threads () : 1,
                       rgb_at_job, &job);
}
