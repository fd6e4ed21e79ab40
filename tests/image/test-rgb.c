/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of the conversion back to RGB that keeps the target's chromaticity: against the
 * rule written out plainly, whole and at a list of pixels split between threads; and of
 * the crop to Y, U, V on both kinds of photo. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-image.h"

#define KR 0.299
#define KG 0.587
#define KB 0.114

static float
byte_of (double v)
{
  if (!(v > 0.0))
    return 0;
  if (v >= 255.0)
    return 255;
  return (float) (guint8) (v + 0.5);
}

/* doc/algorithm.md §4's rule, one corner at a time: of the 8 corners of the unit cube
 * around @c, the one of least chromaticity error whose Y is within 0.75 of @y. */
static void
round_plainly (const double c[3], double y, float out[3])
{
  double lo[3], s = c[0] + c[1] + c[2], best = G_MAXDOUBLE;
  int pick = -1;

  for (int i = 0; i < 3; i++)
    lo[i] = floor (CLAMP (c[i], 0.0, 255.0));
  for (int k = 0; k < 8 && s > 0; k++)
    {
      double q[3], qs, qy, e;

      for (int i = 0; i < 3; i++)
        q[i] = MIN (255.0, lo[i] + ((k >> i) & 1));
      qs = q[0] + q[1] + q[2];
      qy = KR * q[0] + KG * q[1] + KB * q[2];
      if (qs <= 0 || fabs (qy - y) > 0.75)
        continue;
      e = pow (q[0] / qs - c[0] / s, 2) + pow (q[1] / qs - c[1] / s, 2);
      if (e < best)
        {
          best = e;
          pick = k;
        }
    }
  for (int i = 0; i < 3; i++)
    out[i] = pick < 0 ? byte_of (c[i]) : (float) MIN (255.0, lo[i] + ((pick >> i) & 1));
}

static void
convert_plainly (float y, float y0, float u, float v, float out[3])
{
  double r0 = (double) y0 + v, b0 = (double) y0 + u, g0 = (y0 - KR * r0 - KB * b0) / KG;
  double ra = (double) y + v, ba = (double) y + u, ga = (y - KR * ra - KB * ba) / KG;
  double w = y0 > 0 ? MIN (1.0, y0 / 8.0) : 0.0, k = y0 > 0 ? y / (double) y0 : 1.0;
  double c[3] = { w * r0 * k + (1 - w) * ra, w * g0 * k + (1 - w) * ga,
                  w * b0 * k + (1 - w) * ba };
  double top = MAX (c[0], MAX (c[1], c[2]));

  if (y == y0)
    {
      double vr = (double) y + v, vb = (double) y + u;

      out[0] = byte_of (vr);
      out[1] = byte_of ((y - KR * vr - KB * vb) / KG);
      out[2] = byte_of (vb);
      return;
    }
  if (top > 255.0)
    {
      double t = y < 255.0 ? (255.0 - y) / (top - y) : 0.0;

      for (int i = 0; i < 3; i++)
        c[i] = y + (c[i] - y) * t;
    }
  round_plainly (c, y, out);
}

/* Target colours and new lumas of every kind: dark (the blend below 8), black, bright
 * past 255, unchanged, and integer lumas, which put corners exactly 0.75 away. */
static void
fill_pixels (CreaseImage *y, CreaseImage *yuv, GRand *rand)
{
  gsize n = crease_image_n_pixels (y);
  float *py = crease_image_plane (y, 0), *p0 = crease_image_plane (yuv, 0);
  float *pu = crease_image_plane (yuv, 1), *pv = crease_image_plane (yuv, 2);

  for (gsize i = 0; i < n; i++)
    {
      int kind = g_rand_int_range (rand, 0, 6);

      p0[i] = (float) g_rand_double_range (rand, 0, kind == 1 ? 10 : 255);
      pu[i] = (float) g_rand_double_range (rand, -60, 60);
      pv[i] = (float) g_rand_double_range (rand, -60, 60);
      py[i] = p0[i] + (float) g_rand_double_range (rand, -40, 40);
      if (kind == 2)
        p0[i] = 0;
      else if (kind == 3)
        py[i] = (float) g_rand_double_range (rand, 240, 270);
      else if (kind == 4)
        py[i] = p0[i];
      else if (kind == 5)
        py[i] = floorf (py[i]);
    }
}

static void
assert_pixel (const CreaseImage *rgb, gsize i, const float want[3])
{
  for (int c = 0; c < 3; c++)
    g_assert_cmpfloat (crease_image_plane ((CreaseImage *) rgb, c)[i], ==, want[c]);
}

static void
test_keeping_chroma (void)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (7);
  g_autoptr (CreaseImage) y = crease_image_new (400, 300, 1);
  g_autoptr (CreaseImage) yuv = crease_image_new (400, 300, 3);
  g_autoptr (CreaseImage) rgb = NULL;
  gsize n = crease_image_n_pixels (y);

  fill_pixels (y, yuv, rand);
  rgb = crease_image_yuv_to_rgb_full (y, yuv, TRUE);
  for (gsize i = 0; i < n; i++)
    {
      float want[3];

      convert_plainly (crease_image_plane (y, 0)[i], crease_image_plane (yuv, 0)[i],
                       crease_image_plane (yuv, 1)[i], crease_image_plane (yuv, 2)[i], want);
      assert_pixel (rgb, i, want);
    }
}

/* At a list long enough to be split between threads: each listed pixel as the whole
 * conversion has it, every other pixel left alone. */
static void
test_at_pixels (void)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (8);
  g_autoptr (CreaseImage) y = crease_image_new (400, 300, 1);
  g_autoptr (CreaseImage) yuv = crease_image_new (400, 300, 3);
  g_autoptr (GArray) at = g_array_new (FALSE, FALSE, sizeof (guint32));
  gsize n = crease_image_n_pixels (y);

  fill_pixels (y, yuv, rand);
  for (guint32 i = 0; i < n; i++)
    if (g_rand_int_range (rand, 0, 3) == 0)
      g_array_append_val (at, i);
  g_assert_cmpuint (at->len, >, 30000);
  for (int keep = 0; keep < 2; keep++)
    {
      g_autoptr (CreaseImage) whole = crease_image_yuv_to_rgb_full (y, yuv, keep);
      g_autoptr (CreaseImage) part = crease_image_new (400, 300, 3);
      g_autofree gboolean *listed = g_new0 (gboolean, n);

      for (gsize i = 0; i < n * 3; i++)
        part->data[i] = -1;
      crease_image_yuv_to_rgb_full_at (y, yuv, (const guint32 *) at->data, at->len, keep,
                                       part);
      for (guint k = 0; k < at->len; k++)
        listed[g_array_index (at, guint32, k)] = TRUE;
      for (gsize i = 0; i < n; i++)
        for (int c = 0; c < 3; c++)
          g_assert_cmpfloat (crease_image_plane (part, c)[i], ==,
                             listed[i] ? crease_image_plane (whole, c)[i] : -1);
    }
}

/* A box cropped to Y (U, V) from a compact photo: the very floats of its float copy's
 * crop, and of crease_image_luma() and crease_image_rgb_to_yuv() there, on random bytes
 * (every value of each channel) in a box of odd offset and width. */
static void
test_crop_yuv_kinds (void)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (3);
  g_autoptr (CreaseImage) rgb = crease_image_new (515, 9, 3);
  g_autoptr (CreaseImage) compact = NULL, luma = NULL, yuv = NULL;
  CreaseRect all = { 0, 0, 515, 9 }, box = { 3, 1, 509, 7 };

  for (gsize i = 0; i < 3 * crease_image_n_pixels (rgb); i++)
    rgb->data[i] = g_rand_int_range (rand, 0, 256);
  compact = crease_image_crop_compact (rgb, &all);
  g_assert_true (crease_image_is_compact (compact));
  luma = crease_image_luma (rgb);
  yuv = crease_image_rgb_to_yuv (rgb);
  for (int full = 0; full < 2; full++)
    {
      g_autoptr (CreaseImage) a = crease_image_crop_yuv (compact, &box, full);
      g_autoptr (CreaseImage) b = crease_image_crop_yuv (rgb, &box, full);
      const CreaseImage *whole = full ? yuv : luma;

      gsize row = box.width * sizeof (float);

      g_assert_cmpmem (a->data, a->channels * crease_image_n_pixels (a) * sizeof (float),
                       b->data, b->channels * crease_image_n_pixels (b) * sizeof (float));
      for (int c = 0; c < a->channels; c++)
        for (int y = 0; y < box.height; y++)
          g_assert_cmpmem (crease_image_plane (a, c) + y * box.width, row,
                           crease_image_plane (whole, c) + (box.y + y) * 515 + box.x, row);
    }
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/rgb/keeping-chroma", test_keeping_chroma);
  g_test_add_func ("/rgb/at-pixels", test_at_pixels);
  g_test_add_func ("/rgb/crop-yuv-kinds", test_crop_yuv_kinds);
  return g_test_run ();
}
