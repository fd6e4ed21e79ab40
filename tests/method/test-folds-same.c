/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The folds filter (doc/algorithm.md §5a) and the blur it runs on, against plain scalar
 * loops of the same arithmetic: the pool's bands and the SSE2 lanes change no bit. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-eri.h"
#include "crease-folds.h"
#include "crease-plane.h"
#include "test-util.h"

/* The blur one row and one column at a time, in crease-eri.c's order: w0 · p[x], then
 * + w_k · (p[x - k] + p[x + k]) for k = 1 … r, the border replicated. */
static void
plain_blur (const float *in, float *out, int w, int h, double sigma)
{
  int r = (int) ceil (4.0 * sigma);
  double *wd = g_new (double, r + 1), sum = 0.0;
  float *wk = g_new (float, r + 1), *tmp = g_new (float, (gsize) w * h);

  for (int k = 0; k <= r; k++)
    {
      wd[k] = k == 0 ? 1.0 : exp (-(double) k * k / (2.0 * sigma * sigma));
      sum += k == 0 ? wd[k] : 2.0 * wd[k];
    }
  for (int k = 0; k <= r; k++)
    wk[k] = (float) (wd[k] / sum);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        const float *row = in + (gsize) y * w;
        float s = wk[0] * row[x];

        for (int k = 1; k <= r; k++)
          s += wk[k] * (row[CLAMP (x - k, 0, w - 1)] + row[CLAMP (x + k, 0, w - 1)]);
        tmp[(gsize) y * w + x] = s;
      }
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        float s = wk[0] * tmp[(gsize) y * w + x];

        for (int k = 1; k <= r; k++)
          s += wk[k] * (tmp[(gsize) CLAMP (y - k, 0, h - 1) * w + x]
                        + tmp[(gsize) CLAMP (y + k, 0, h - 1) * w + x]);
        out[(gsize) y * w + x] = s;
      }
  g_free (wd);
  g_free (wk);
  g_free (tmp);
}

static float
at (const float *p, int w, int h, int x, int y)
{
  return p[(gsize) CLAMP (y, 0, h - 1) * w + CLAMP (x, 0, w - 1)];
}

/* §5a's five steps on a whole plane, one pixel at a time. */
static void
plain_folds (const float *d, int w, int h, double iod, const CreaseFoldsParams *pr, float *out)
{
  gsize n = (gsize) w * h;
  double sl = pr->smooth_iod * iod, sg = pr->gradient_iod * iod, rho = pr->tensor_iod * iod;
  double sa = pr->along_iod * iod, span = MAX (pr->keep_hi - pr->keep_lo, 1e-6), ksum = 0.0;
  int radius = (int) ceil (3.0 * sa);
  float *l = g_new (float, n), *b = g_new (float, n), *g = g_new (float, n);
  float *j[3], *jb[3], *s = g_new (float, n), *eb = g_new (float, n), *es = g_new (float, n);
  double *kernel = g_new (double, 2 * radius + 1);

  for (int c = 0; c < 3; c++)
    j[c] = g_new (float, n), jb[c] = g_new (float, n);
  plain_blur (d, l, w, h, sl);
  for (gsize i = 0; i < n; i++)
    b[i] = d[i] - l[i];
  plain_blur (b, g, w, h, sg);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        gsize i = (gsize) y * w + x;
        float gx = 0.5f * (at (g, w, h, x + 1, y) - at (g, w, h, x - 1, y));
        float gy = 0.5f * (at (g, w, h, x, y + 1) - at (g, w, h, x, y - 1));

        j[0][i] = gx * gx, j[1][i] = gx * gy, j[2][i] = gy * gy;
      }
  for (int c = 0; c < 3; c++)
    plain_blur (j[c], jb[c], w, h, rho);
  for (int k = -radius; k <= radius; k++)
    ksum += kernel[k + radius] = exp (-0.5 * k * k / (sa * sa));
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        gsize i = (gsize) y * w + x;
        double theta = 0.5 * atan2 (2.0 * jb[1][i], jb[0][i] - jb[2][i]), sum = 0.0;
        float dx = (float) -sin (theta), dy = (float) cos (theta);

        for (int k = -radius; k <= radius; k++)
          sum += kernel[k + radius] * crease_plane_bilinearf (b, w, h, x + k * dx, y + k * dy);
        s[i] = (float) (sum / ksum);
      }
  for (gsize i = 0; i < n; i++)
    g[i] = b[i] * b[i], j[0][i] = s[i] * s[i];
  plain_blur (g, eb, w, h, rho);
  plain_blur (j[0], es, w, h, rho);
  for (gsize i = 0; i < n; i++)
    {
      double t = CLAMP ((es[i] / (eb[i] + 0.25) - pr->keep_lo) / span, 0.0, 1.0);
      float gate = (float) (t * t * (3.0 - 2.0 * t));

      out[i] = l[i] + gate * s[i];
    }
  for (int c = 0; c < 3; c++)
    g_free (j[c]), g_free (jb[c]);
  g_free (l), g_free (b), g_free (g), g_free (s), g_free (eb), g_free (es), g_free (kernel);
}

/* Folds at every angle (circles of ridges) over noise and a shading slope. */
static float *
test_plane (int w, int h, guint32 seed)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (seed);
  float *p = g_new (float, (gsize) w * h);

  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        double r = hypot (x - 0.4 * w, y - 0.6 * h);

        p[(gsize) y * w + x] = (float) (12.0 * sin (r / 3.0) + 0.05 * x - 0.03 * y
                                        + g_rand_double_range (rand, -6.0, 6.0));
      }
  return p;
}

/* The blur on a part of the plane (inside it, at its corners, one pixel): the whole
 * blur's values there to the bit (@want), the other pixels left as they were. */
static void
blur_parts_same (const float *in, const float *want, int w, int h, double sigma)
{
  const CreaseBox parts[] = { { w / 5, h / 4, w - 1 - w / 3, h - 1 - h / 5 },
                              { 0, 0, w / 2, h - 1 }, { w / 3, h / 2, w - 1, h - 1 },
                              { w / 2, h / 2, w / 2, h / 2 } };
  g_autofree float *got = g_new (float, (gsize) w * h);

  for (guint k = 0; k < G_N_ELEMENTS (parts); k++)
    {
      const CreaseBox *b = &parts[k];

      for (gsize i = 0; i < (gsize) w * h; i++)
        got[i] = -1e9f;
      crease_gaussian_blur_part (in, got, w, h, sigma, b);
      for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
          {
            gsize i = (gsize) y * w + x;

            if (x >= b->x0 && x <= b->x1 && y >= b->y0 && y <= b->y1)
              g_assert_true (memcmp (&got[i], &want[i], sizeof (float)) == 0);
            else
              g_assert_cmpfloat (got[i], ==, -1e9f);
          }
    }
}

/* Over 2^18 pixels, so that the blur's rows go to the pool, and planes narrower than a
 * block of lanes or leaving a tail beside them, each with the SSE2 lanes ("4") and with
 * the lanes the processor has. */
static void
blur_same (const char *lanes)
{
  const int sizes[][2] = { { 733, 611 }, { 45, 37 }, { 7, 50 }, { 1, 9 } };
  const double sigmas[] = { 0.6, 1.0, 4.7, 9.36 };

  g_setenv ("CREASE_FOLDS_LANES", lanes, TRUE);
  for (guint s = 0; s < G_N_ELEMENTS (sizes); s++)
    {
      int w = sizes[s][0], h = sizes[s][1];
      g_autofree float *in = test_plane (w, h, 3);
      g_autofree float *got = g_new (float, (gsize) w * h), *want = g_new (float, (gsize) w * h);

      for (guint k = 0; k < G_N_ELEMENTS (sigmas); k++)
        {
          crease_gaussian_blur (in, got, w, h, sigmas[k]);
          plain_blur (in, want, w, h, sigmas[k]);
          g_assert_true (memcmp (got, want, (gsize) w * h * sizeof (float)) == 0);
          blur_parts_same (in, want, w, h, sigmas[k]);
        }
    }
  g_unsetenv ("CREASE_FOLDS_LANES");
}

static void
test_blur_bands (void)
{
  blur_same ("8");
}

static void
test_blur_bands_sse2 (void)
{
  blur_same ("4");
}

/* The whole filter on a box that reaches two edges of the plane (the clamped samples)
 * and on one inside it, both of over 2^18 pixels, with widths that leave a scalar tail
 * beside the lanes; @lanes "4" for the SSE2 lanes where AVX2's eight would run. */
static void
filter_same (const char *lanes)
{
  const int w = 811, h = 700;
  const CreaseRect boxes[] = { { 0, 0, 597, 533 }, { 93, 71, 645, 470 }, { 200, 150, 611, 550 } };
  g_autofree float *d = test_plane (w, h, 11);
  g_autofree float *got = g_new (float, (gsize) w * h), *want = NULL;
  g_autofree float *kept = g_new (float, (gsize) w * h);
  /* Kept planes holding what no filtering would leave: each box must write before it reads. */
  CreaseFoldsScratch scratch = { g_new (float, 9 * 611 * 550), 9 * 611 * 550 };
  CreaseFoldsParams params;

  for (gsize i = 0; i < scratch.len; i++)
    scratch.planes[i] = NAN;
  g_setenv ("CREASE_FOLDS_LANES", lanes, TRUE);
  crease_folds_params_init (&params);
  for (guint k = 0; k < G_N_ELEMENTS (boxes); k++)
    {
      const CreaseRect *b = &boxes[k];
      g_autofree float *crop = g_new (float, (gsize) b->width * b->height);

      for (int y = 0; y < b->height; y++)
        memcpy (crop + (gsize) y * b->width, d + (gsize) (b->y + y) * w + b->x,
                b->width * sizeof (float));
      g_free (want);
      want = g_new (float, (gsize) b->width * b->height);
      plain_folds (crop, b->width, b->height, 234.1, &params, want);
      crease_folds_filter_box (d, w, h, b, 234.1, &params, got);
      crease_folds_filter_box_kept (d, w, h, b, 234.1, &params, NULL, &scratch, kept);
      g_assert_true (memcmp (kept, got, (gsize) w * h * sizeof (float)) == 0);
      /* On the box alone: the same bytes there, nothing written elsewhere. */
      for (gsize i = 0; i < (gsize) w * h; i++)
        kept[i] = -7.0f;
      crease_folds_filter_box_into (d, w, h, b, 234.1, &params, NULL, &scratch, kept);
      for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
          {
            gsize i = (gsize) y * w + x;
            gboolean in_box = x >= b->x && x < b->x + b->width && y >= b->y && y < b->y + b->height;

            g_assert_true (in_box ? memcmp (&kept[i], &got[i], sizeof (float)) == 0 : kept[i] == -7.0f);
          }
      for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
          {
            gboolean in_box = x >= b->x && x < b->x + b->width && y >= b->y && y < b->y + b->height;
            float expected = in_box ? want[(gsize) (y - b->y) * b->width + x - b->x]
                                    : d[(gsize) y * w + x];

            if (memcmp (&got[(gsize) y * w + x], &expected, sizeof (float)) != 0)
              g_error ("box %u: (%d, %d) is %.9g, the plain loops give %.9g", k, x, y,
                       got[(gsize) y * w + x], expected);
          }
    }
  crease_folds_scratch_clear (&scratch);
}

static void
test_filter_same (void)
{
  filter_same ("any");
}

static void
test_filter_same_sse2 (void)
{
  filter_same ("4");
}

/* Mostly texture, with faint rings: a gate between nothing kept and all kept, where a
 * wrong S or direction near the pixels read shows. */
static float *
textured_plane (int w, int h, guint32 seed)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (seed);
  float *p = g_new (float, (gsize) w * h);

  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      p[(gsize) y * w + x] = (float) (4.5 * sin (hypot (x - 0.4 * w, y - 0.6 * h) / 3.0)
                                      + g_rand_double_range (rand, -10.0, 10.0));
  return p;
}

/* The pixels read (BM and its eight neighbours) of one filtering for @read alone, on
 * @scratch, against the whole filter's; returns how many were compared. */
static int
read_same (const float *d, int w, int h, const CreaseRect *box, const CreaseFoldsParams *params,
           const CreaseLabels *read, CreaseFoldsScratch *scratch, float *whole, float *got)
{
  int checked = 0;

  crease_folds_filter_box (d, w, h, box, 234.1, params, whole);
  crease_folds_filter_box_kept (d, w, h, box, 234.1, params, read, scratch, got);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        gboolean near = FALSE;

        for (int dy = -1; dy <= 1; dy++)
          for (int dx = -1; dx <= 1; dx++)
            near |= x + dx >= 0 && x + dx < w && y + dy >= 0 && y + dy < h
                    && read->data[(gsize) (y + dy) * w + x + dx] != 0;
        if (!near)
          continue;
        checked++;
        if (memcmp (&got[(gsize) y * w + x], &whole[(gsize) y * w + x], sizeof (float)) != 0)
          g_error ("(%d, %d) is %.9g filtered for the regions, %.9g filtered whole", x, y,
                   got[(gsize) y * w + x], whole[(gsize) y * w + x]);
      }
  return checked;
}

/* Filtered for the pixels a map's regions read (a drag's preview), the output is the
 * whole filtering's to the byte on the painted pixels and their eight neighbours: regions
 * of several shapes, one at the box's edge, one a single pixel, and a thin line. */
static void
filter_read (const char *lanes)
{
  const int w = 811, h = 700;
  const CreaseRect box = { 93, 71, 645, 470 };
  g_autofree float *d = textured_plane (w, h, 5);
  g_autofree float *whole = g_new (float, (gsize) w * h), *got = g_new (float, (gsize) w * h);
  g_autoptr (CreaseLabels) read = crease_labels_new (w, h);
  /* Kept planes holding what no filtering would leave: a pixel read that depends on one
   * a blur left out is NaN. */
  CreaseFoldsScratch scratch = { g_new (float, 9 * 645 * 470), 9 * 645 * 470, NULL, 0 };
  CreaseFoldsParams params;

  for (gsize i = 0; i < scratch.len; i++)
    scratch.planes[i] = NAN;
  g_setenv ("CREASE_FOLDS_LANES", lanes, TRUE);
  crease_folds_params_init (&params);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      if (hypot (x - 300, y - 250) < 40 || (x >= 93 && x < 130 && y >= 300 && y < 340)
          || (x == 500 && y == 400) || (y == 450 && x >= 350 && x < 600))
        read->data[(gsize) y * w + x] = 1 + (x > 400);
  g_assert_cmpint (read_same (d, w, h, &box, &params, read, &scratch, whole, got), >, 5000);
  /* Also with a gate that never saturates: the default's is 0 or 1 on much of the plane,
   * where a small change of the energies changes no bit. */
  params.keep_lo = 0.0;
  params.keep_hi = 8.0;
  g_assert_cmpint (read_same (d, w, h, &box, &params, read, &scratch, whole, got), >, 5000);
  /* The same scratch after the map changed (the line erased, a disc painted): the pixels
   * needed are found again, not kept from the map before. */
  for (int x = 350; x < 600; x++)
    read->data[(gsize) 450 * w + x] = 0;
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      if (hypot (x - 620, y - 180) < 25)
        read->data[(gsize) y * w + x] = 2;
  g_assert_cmpint (read_same (d, w, h, &box, &params, read, &scratch, whole, got), >, 5000);
  crease_folds_scratch_clear (&scratch);
}

static void
test_filter_read (void)
{
  filter_read ("any");
}

static void
test_filter_read_sse2 (void)
{
  filter_read ("4");
}

/* NaN input (D_src is NaN outside the area in a drag's preview) gives a NaN direction
 * near it: the smoothing along takes that as no smoothing, reads only inside the plane,
 * and the NaN reaches no pixel beyond the filter's reach (24 pixels at this IOD), where
 * the output is that of the same plane with the NaN pixel finite. */
static void
nan_direction (const char *lanes)
{
  const int w = 160, h = 120, reach = 30;
  const CreaseRect box = { 0, 0, w, h };
  g_autofree float *d = textured_plane (w, h, 9);
  g_autofree float *finite = g_new (float, (gsize) w * h), *got = g_new (float, (gsize) w * h);
  g_autofree float *kept = g_new (float, (gsize) w * h);
  g_autoptr (CreaseLabels) read = crease_labels_new (w, h);
  CreaseFoldsScratch scratch = { NULL, 0, NULL, 0 };
  CreaseFoldsParams params;
  int nan_out = 0;

  g_setenv ("CREASE_FOLDS_LANES", lanes, TRUE);
  crease_folds_params_init (&params);
  crease_folds_filter_box (d, w, h, &box, 60.0, &params, finite);
  d[60 * w + 80] = NAN;
  crease_folds_filter_box (d, w, h, &box, 60.0, &params, got);
  for (int y = 55; y <= 65; y++)
    for (int x = 75; x <= 85; x++)
      read->data[(gsize) y * w + x] = 1;
  read->data[10 * w + 10] = 2;
  crease_folds_filter_box_kept (d, w, h, &box, 60.0, &params, read, &scratch, kept);
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        gsize i = (gsize) y * w + x;

        nan_out += isnan (got[i]);
        if (MAX (ABS (x - 80), ABS (y - 60)) > reach)
          g_assert_true (memcmp (&got[i], &finite[i], sizeof (float)) == 0);
      }
  g_assert_cmpint (nan_out, >, 0);
  g_assert_true (memcmp (&kept[10 * w + 10], &finite[10 * w + 10], sizeof (float)) == 0);
  crease_folds_scratch_clear (&scratch);
}

static void
test_nan_direction (void)
{
  nan_direction ("any");
}

static void
test_nan_direction_sse2 (void)
{
  nan_direction ("4");
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/folds-same/blur-bands", test_blur_bands);
  g_test_add_func ("/folds-same/blur-bands-sse2", test_blur_bands_sse2);
  g_test_add_func ("/folds-same/filter", test_filter_same);
  g_test_add_func ("/folds-same/filter-sse2", test_filter_same_sse2);
  g_test_add_func ("/folds-same/filter-read", test_filter_read);
  g_test_add_func ("/folds-same/filter-read-sse2", test_filter_read_sse2);
  g_test_add_func ("/folds-same/nan-direction", test_nan_direction);
  g_test_add_func ("/folds-same/nan-direction-sse2", test_nan_direction_sse2);
  return g_test_run ();
}
