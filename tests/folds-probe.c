/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The probe of doc/algorithm.md §5a, for tests/pipeline/test-folds.c and
 * tests/tools/folds-lab.c: known folds and a known texture change added to a real source
 * expression, mapped with --detail all and folds, their responses compared. */
#include "config.h"

#include <math.h>

#include "folds-probe.h"
#include "test-util.h"

/* Known additions, in F_se's pixels: ridges along each region (dark Gaussian lines) and
 * a texture change that exists only in the expression (isotropic dots and blotches). */
#define RIDGE_SIGMA 2.0
#define RIDGE_DEPTH 20.0
#define DOT_SIGMA 0.9
#define DOT_AMPLITUDE 14.0
#define DOT_AREA 40.0       /* one dot per this many region pixels */
#define BLOTCH_SIGMA 3.0
#define BLOTCH_AMPLITUDE 8.0
#define BLOTCH_AREA 150.0



static float
segment_distance2 (double px, double py, double ax, double ay, double bx, double by)
{
  double vx = bx - ax, vy = by - ay, t = ((px - ax) * vx + (py - ay) * vy) / (vx * vx + vy * vy);

  t = CLAMP (t, 0.0, 1.0);
  return (float) ((px - ax - t * vx) * (px - ax - t * vx) + (py - ay - t * vy) * (py - ay - t * vy));
}

/* One line per region through its centroid along its longer principal axis, over the
 * middle 70 % of its extent along it. */
static void
add_ridges (const CreaseLabels *labels, float *out)
{
  int w = labels->width, h = labels->height;

  for (int r = 1; r < 256; r++)
    {
      double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0, ux, uy, lo = G_MAXDOUBLE, hi = -G_MAXDOUBLE;
      double cx, cy, theta, ax, ay, bx, by;

      for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
          if (labels->data[(gsize) y * w + x] == r)
            n++, sx += x, sy += y, sxx += (double) x * x, sxy += (double) x * y, syy += (double) y * y;
      if (n < 50)
        continue;
      cx = sx / n, cy = sy / n;
      theta = 0.5 * atan2 (2 * (sxy / n - cx * cy), (sxx / n - cx * cx) - (syy / n - cy * cy));
      ux = cos (theta), uy = sin (theta);
      for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
          if (labels->data[(gsize) y * w + x] == r)
            {
              double t = (x - cx) * ux + (y - cy) * uy;
              lo = MIN (lo, t);
              hi = MAX (hi, t);
            }
      ax = cx + 0.7 * lo * ux, ay = cy + 0.7 * lo * uy;
      bx = cx + 0.7 * hi * ux, by = cy + 0.7 * hi * uy;
      for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
          {
            float d2 = segment_distance2 (x, y, ax, ay, bx, by);

            if (d2 < 36 * RIDGE_SIGMA * RIDGE_SIGMA)
              out[(gsize) y * w + x] -= (float) (RIDGE_DEPTH * exp (-d2 / (2 * RIDGE_SIGMA * RIDGE_SIGMA)));
          }
    }
}

static void
add_blobs (const CreaseLabels *labels, GRand *rand, double sigma, double amplitude,
           double area, float *out)
{
  int w = labels->width, h = labels->height, reach = (int) ceil (4 * sigma);
  gsize painted = 0;
  int placed = 0;

  for (gsize i = 0; i < (gsize) w * h; i++)
    painted += labels->data[i] != 0;
  while (placed < painted / area)
    {
      int cx = g_rand_int_range (rand, 0, w), cy = g_rand_int_range (rand, 0, h);
      double sign = g_rand_boolean (rand) ? 1.0 : -1.0;
      double fx = g_rand_double (rand) - 0.5, fy = g_rand_double (rand) - 0.5;

      if (!labels->data[(gsize) cy * w + cx])
        continue;
      placed++;
      for (int y = MAX (0, cy - reach); y <= MIN (h - 1, cy + reach); y++)
        for (int x = MAX (0, cx - reach); x <= MIN (w - 1, cx + reach); x++)
          {
            double d2 = (x - cx - fx) * (x - cx - fx) + (y - cy - fy) * (y - cy - fy);
            out[(gsize) y * w + x] += (float) (sign * amplitude * exp (-d2 / (2 * sigma * sigma)));
          }
    }
}

void
probe_load (Probe *pr, const char *source, const char *target)
{
  const char *kinds[3] = { "neutral", "smiling", "neutral" };
  const char *ids[3] = { source, source, target };
  g_autofree char *labels = test_face_path ("smiling", source, ".labels.png");
  g_autoptr (GError) error = NULL;
  g_autoptr (GRand) rand = g_rand_new_with_seed (17);
  gsize n;

  crease_inputs_init (&pr->in);
  for (int i = 0; i < 3; i++)
    {
      g_autofree char *jpg = test_face_path (kinds[i], ids[i], ".jpg");
      g_autofree char *pts = test_face_path (kinds[i], ids[i], ".pts");
      pr->in.image[i] = crease_image_load (jpg, &error);
      g_assert_no_error (error);
      pr->in.landmarks[i] = crease_landmarks_load (pts, &error);
      g_assert_no_error (error);
    }
  pr->in.labels = crease_labels_load (labels, &error);
  g_assert_no_error (error);
  /* Linear maps: λ = 1, no flow, the target's lips, luma only. */
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    pr->in.params.lambda_override[r] = 1.0;
  pr->in.params.align_source = CREASE_ALIGN_OFF;
  pr->in.params.mouth = CREASE_MOUTH_TARGET;
  pr->in.params.colour = CREASE_COLOUR_LUMA;
  pr->se = crease_image_ref (pr->in.image[CREASE_ROLE_SE]);
  n = crease_image_n_pixels (pr->se);
  pr->ridges = g_new0 (float, n);
  pr->texture = g_new0 (float, n);
  add_ridges (pr->in.labels, pr->ridges);
  add_blobs (pr->in.labels, rand, DOT_SIGMA, DOT_AMPLITUDE, DOT_AREA, pr->texture);
  add_blobs (pr->in.labels, rand, BLOTCH_SIGMA, BLOTCH_AMPLITUDE, BLOTCH_AREA, pr->texture);
}

void
probe_clear (Probe *pr)
{
  crease_image_unref (pr->se);
  g_free (pr->ridges);
  g_free (pr->texture);
  crease_inputs_clear (&pr->in);
}

/* D_syn of DaWF with F_se plus the chosen additions (added to R, G and B alike: to Y). */
float *
probe_run (Probe *pr, CreasePipeline *p, CreaseDetailMode detail, gboolean ridges,
           gboolean texture)
{
  g_autoptr (CreaseImage) se = crease_image_copy (pr->se);
  g_autoptr (CreaseResult) result = NULL;
  g_autoptr (GError) error = NULL;
  gsize n = crease_image_n_pixels (se), m;

  for (int c = 0; c < 3; c++)
    {
      float *plane = crease_image_plane (se, c);

      for (gsize i = 0; i < n; i++)
        plane[i] += (ridges ? pr->ridges[i] : 0.0f) + (texture ? pr->texture[i] : 0.0f);
    }
  crease_image_unref (pr->in.image[CREASE_ROLE_SE]);
  pr->in.image[CREASE_ROLE_SE] = crease_image_ref (se);
  pr->in.params.detail = detail;
  result = crease_pipeline_run (p, &pr->in, CREASE_METHOD_DAWF, CREASE_RUN_EXACT, NULL, &error);
  g_assert_no_error (error);
  g_assert_cmpint (result->detail, ==, detail);
  m = crease_image_n_pixels (result->d_syn_dawf);
  return g_memdup2 (crease_image_plane (result->d_syn_dawf, 0), m * sizeof (float));
}





void
paper_run (Probe *pr, CreasePipeline *p, Paper *paper)
{
  paper->both = probe_run (pr, p, CREASE_DETAIL_ALL, TRUE, TRUE);
  paper->tex = probe_run (pr, p, CREASE_DETAIL_ALL, FALSE, TRUE);
  paper->rid = probe_run (pr, p, CREASE_DETAIL_ALL, TRUE, FALSE);
}

void
paper_clear (Paper *paper)
{
  g_free (paper->both);
  g_free (paper->tex);
  g_free (paper->rid);
}

Figures
probe_figures (Probe *pr, CreasePipeline *p, const Paper *paper, gsize n)
{
  const float *a_both = paper->both, *a_tex = paper->tex, *a_rid = paper->rid;
  g_autofree float *f_both = probe_run (pr, p, CREASE_DETAIL_FOLDS, TRUE, TRUE);
  g_autofree float *f_tex = probe_run (pr, p, CREASE_DETAIL_FOLDS, FALSE, TRUE);
  g_autofree float *f_rid = probe_run (pr, p, CREASE_DETAIL_FOLDS, TRUE, FALSE);
  double ff = 0, fa = 0, aa = 0, tf = 0, ta = 0;
  Figures fig;

  /* A response is what an addition changes in the presence of the other. */
  for (gsize i = 0; i < n; i++)
    {
      double rf = f_both[i] - f_tex[i], ra = a_both[i] - a_tex[i];
      double xf = f_both[i] - f_rid[i], xa = a_both[i] - a_rid[i];

      ff += rf * rf, fa += rf * ra, aa += ra * ra;
      tf += xf * xf, ta += xa * xa;
    }
  g_assert_cmpfloat (aa, >, 0.0);
  g_assert_cmpfloat (ta, >, 0.0);
  fig.projection = fa / aa;
  fig.correlation = fa / sqrt (ff * aa);
  fig.texture = sqrt (tf / ta);
  return fig;
}

gsize
probe_grid_size (Probe *pr, CreasePipeline *p)
{
  g_autoptr (CreaseResult) r = crease_pipeline_run (p, &pr->in, CREASE_METHOD_WARP,
                                                    CREASE_RUN_EXACT, NULL, NULL);

  g_assert_nonnull (r);
  return (gsize) r->width * r->height;
}
