/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of doc/algorithm.md §5 region analysis: checks, exact distance transform, percentiles. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-error.h"
#include "crease-regions.h"
#include "test-util.h"

/* O(n²) reference: squared distance to the nearest pixel of another label, or to the
 * ring of pixels just beyond the border. */
static double
brute_distance (const CreaseLabels *l, int x, int y)
{
  guint8 r = l->data[y * l->width + x];
  double best;
  int e;

  e = MIN (MIN (x + 1, y + 1), MIN (l->width - x, l->height - y));
  best = (double) e * e;
  for (int qy = 0; qy < l->height; qy++)
    for (int qx = 0; qx < l->width; qx++)
      if (l->data[qy * l->width + qx] != r)
        {
          double d = (double) (qx - x) * (qx - x) + (double) (qy - y) * (qy - y);

          best = MIN (best, d);
        }
  return sqrt (best);
}

static void
check_edt_brute (const CreaseLabels *l)
{
  gsize n = (gsize) l->width * l->height;
  float *dist = g_new (float, n);

  for (gsize i = 0; i < n; i++)
    dist[i] = -1.0f;
  crease_distance_transform (l, dist);
  for (int y = 0; y < l->height; y++)
    for (int x = 0; x < l->width; x++)
      {
        gsize i = (gsize) y * l->width + x;
        double want = l->data[i] == 0 ? 0.0 : brute_distance (l, x, y);

        if (fabs (dist[i] - want) > 1e-5)
          g_error ("EDT %d×%d at (%d, %d) label %d: got %g, want %g",
                   l->width, l->height, x, y, l->data[i], dist[i], want);
      }
  g_free (dist);
}

/* Paints random discs and rectangles of labels 1..@k (later ones over earlier ones), so
 * that regions touch each other and the border and have interiors deep enough for the
 * second (row) pass of the transform to matter. */
static void
paint_blobs (CreaseLabels *l, GRand *rand, int k, int n_blobs)
{
  for (int b = 0; b < n_blobs; b++)
    {
      guint8 r = (guint8) g_rand_int_range (rand, 0, k + 1);
      int cx = g_rand_int_range (rand, -2, l->width + 2);
      int cy = g_rand_int_range (rand, -2, l->height + 2);
      int rad = g_rand_int_range (rand, 1, MAX (2, MAX (l->width, l->height) / 3));
      gboolean disc = g_rand_boolean (rand);

      for (int y = 0; y < l->height; y++)
        for (int x = 0; x < l->width; x++)
          {
            int dx = x - cx, dy = y - cy;
            gboolean in = disc ? dx * dx + dy * dy <= rad * rad
                               : ABS (dx) <= rad && ABS (dy) <= rad / 2;

            if (in)
              l->data[y * l->width + x] = r;
          }
    }
}

static void
test_edt_random (void)
{
  static const int sizes[][2] = {
    { 1, 1 }, { 1, 9 }, { 9, 1 }, { 2, 2 }, { 7, 5 }, { 16, 16 }, { 31, 17 }, { 17, 40 },
    { 64, 48 },
  };
  GRand *rand = g_rand_new_with_seed (20011);

  for (guint s = 0; s < G_N_ELEMENTS (sizes); s++)
    for (int trial = 0; trial < 6; trial++)
      {
        CreaseLabels *l = crease_labels_new (sizes[s][0], sizes[s][1]);
        gsize n = (gsize) l->width * l->height;

        if (trial < 2)   /* salt and pepper: many tiny regions of different labels */
          for (gsize i = 0; i < n; i++)
            l->data[i] = (guint8) g_rand_int_range (rand, 0, 4);
        else
          paint_blobs (l, rand, trial == 5 ? 1 : 4, 3 + trial * 2);
        check_edt_brute (l);
        crease_labels_free (l);
      }
  g_rand_free (rand);
}

static void
test_edt_hand (void)
{
  /* A full 5×3 region of label 7: d is the distance to the border ring. */
  CreaseLabels *l = crease_labels_new (5, 3);
  float dist[15];
  static const float want[15] = {
    1, 1, 1, 1, 1,
    1, 2, 2, 2, 1,
    1, 1, 1, 1, 1,
  };

  memset (l->data, 7, 15);
  crease_distance_transform (l, dist);
  for (int i = 0; i < 15; i++)
    g_assert_cmpfloat_with_epsilon (dist[i], want[i], 1e-6);

  /* Two labels side by side: each is "not in" for the other. A 0 pixel gets 0. */
  memset (l->data, 1, 15);
  for (int y = 0; y < 3; y++)
    l->data[y * 5 + 3] = l->data[y * 5 + 4] = 2;
  l->data[0] = 0;
  crease_distance_transform (l, dist);
  g_assert_cmpfloat (dist[0], ==, 0.0f);
  g_assert_cmpfloat_with_epsilon (dist[5 + 1], G_SQRT2, 1e-6);   /* (1,1): the 0 at (0,0) */
  g_assert_cmpfloat_with_epsilon (dist[5 + 2], 1.0, 1e-6);    /* next to label 2 */
  g_assert_cmpfloat_with_epsilon (dist[5 + 3], 1.0, 1e-6);    /* label 2 next to label 1 */
  crease_labels_free (l);

  /* A 9×9 block of label 3 inside a ring of zeros, with a zero hole at (2,2). */
  l = crease_labels_new (11, 11);
  for (int y = 1; y < 10; y++)
    for (int x = 1; x < 10; x++)
      l->data[y * 11 + x] = 3;
  l->data[2 * 11 + 2] = 0;
  {
    float d2[121];

    crease_distance_transform (l, d2);
    g_assert_cmpfloat_with_epsilon (d2[5 * 11 + 5], sqrtf (18.0f), 1e-6);   /* hole (2,2) */
    g_assert_cmpfloat_with_epsilon (d2[3 * 11 + 3], sqrtf (2.0f), 1e-6);
    g_assert_cmpfloat_with_epsilon (d2[8 * 11 + 8], 2.0, 1e-6);   /* border zeros at 10 */
  }
  crease_labels_free (l);
}

/* crease_percentile_pair() against crease_percentile() on copies, to the bit: random
 * values with many repeats, negative ones, sizes 1 to 40 000, the ranges' P1 and P99 and
 * other pairs. */
static void
test_percentile_pair (void)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (808);
  const double pairs[][2] = { { 1, 99 }, { 5, 95 }, { 0, 100 }, { 50, 50 }, { 0.5, 37.25 } };

  for (int trial = 0; trial < 300; trial++)
    {
      gsize n = trial < 40 ? (gsize) trial + 1 : (gsize) g_rand_int_range (rand, 1, 40000);
      int levels = g_rand_int_range (rand, 1, 5000);
      g_autofree float *v = g_new (float, n), *copy = g_new (float, n);

      for (gsize i = 0; i < n; i++)
        v[i] = trial % 3 == 0 ? (float) g_rand_double_range (rand, -300, 300)
                              : (float) g_rand_int_range (rand, 0, levels) * 0.37f - 20.0f;
      for (gsize k = 0; k < G_N_ELEMENTS (pairs); k++)
        {
          double lo, hi, want_lo, want_hi;

          crease_percentile_pair (v, n, pairs[k][0], pairs[k][1], &lo, &hi);
          memcpy (copy, v, n * sizeof (float));
          want_lo = crease_percentile (copy, n, pairs[k][0]);
          memcpy (copy, v, n * sizeof (float));
          want_hi = crease_percentile (copy, n, pairs[k][1]);
          g_assert_cmpmem (&lo, sizeof lo, &want_lo, sizeof want_lo);
          g_assert_cmpmem (&hi, sizeof hi, &want_hi, sizeof want_hi);
        }
    }
}

static void
test_percentile (void)
{
  float v[8];
  float one = 42.5f;

  v[0] = 4, v[1] = 1, v[2] = 3, v[3] = 2;
  g_assert_cmpfloat_with_epsilon (crease_percentile (v, 4, 50.0), 2.5, 1e-12);
  v[0] = 4, v[1] = 1, v[2] = 3, v[3] = 2;
  g_assert_cmpfloat_with_epsilon (crease_percentile (v, 4, 5.0), 1.15, 1e-12);
  v[0] = 4, v[1] = 1, v[2] = 3, v[3] = 2;
  g_assert_cmpfloat_with_epsilon (crease_percentile (v, 4, 95.0), 3.85, 1e-12);
  v[0] = 4, v[1] = 1, v[2] = 3, v[3] = 2;
  g_assert_cmpfloat (crease_percentile (v, 4, 0.0), ==, 1.0);
  v[0] = 4, v[1] = 1, v[2] = 3, v[3] = 2;
  g_assert_cmpfloat (crease_percentile (v, 4, 100.0), ==, 4.0);

  g_assert_cmpfloat (crease_percentile (&one, 1, 5.0), ==, 42.5);
  g_assert_cmpfloat (crease_percentile (&one, 1, 95.0), ==, 42.5);

  /* Repeated values: numpy.percentile([5,5,5,1,9,5,5,5], [5, 50, 95]) = 2.4, 5, 7.6 */
  {
    static const float rep[8] = { 5, 5, 5, 1, 9, 5, 5, 5 };
    static const double p[3] = { 5, 50, 95 }, want[3] = { 2.4, 5.0, 7.6 };

    for (int k = 0; k < 3; k++)
      {
        memcpy (v, rep, sizeof rep);
        g_assert_cmpfloat_with_epsilon (crease_percentile (v, 8, p[k]), want[k], 1e-9);
      }
  }
}

static int
cmp_float (gconstpointer a, gconstpointer b)
{
  float x = *(const float *) a, y = *(const float *) b;

  return x < y ? -1 : x > y;
}

/* Against sorting, on random data with many ties, for many p. */
static void
test_percentile_random (void)
{
  GRand *rand = g_rand_new_with_seed (7);

  for (int trial = 0; trial < 200; trial++)
    {
      gsize n = g_rand_int_range (rand, 1, 300);
      float *v = g_new (float, n), *sorted = g_new (float, n);
      int levels = g_rand_int_range (rand, 1, 50);
      double p = g_rand_double_range (rand, 0.0, 100.0), rank, want;
      gsize lo, hi;

      if (trial % 10 == 0)
        p = trial % 20 == 0 ? 0.0 : 100.0;
      for (gsize i = 0; i < n; i++)
        v[i] = sorted[i] = (float) g_rand_int_range (rand, 0, levels) * 0.5f;
      qsort (sorted, n, sizeof (float), cmp_float);
      rank = p / 100.0 * (n - 1);
      lo = (gsize) floor (rank);
      hi = (gsize) ceil (rank);
      want = sorted[lo] + (sorted[hi] - sorted[lo]) * (rank - lo);
      g_assert_cmpfloat_with_epsilon (crease_percentile (v, n, p), want, 1e-9);
      g_free (v);
      g_free (sorted);
    }
  g_rand_free (rand);
}

static void
test_check (void)
{
  CreaseLabels *l = crease_labels_new (10, 8);
  GError *error = NULL;

  g_assert_false (crease_labels_check (l, 10, 8, "the region map", &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_REGIONS);
  g_assert_cmpstr (error->message, ==,
                   "The region map has no region painted: paint at least one wrinkle region");
  g_clear_error (&error);

  l->data[8 * 10 - 1] = 2;
  g_assert_true (crease_labels_check (l, 10, 8, "the region map", &error));
  g_assert_no_error (error);

  g_assert_false (crease_labels_check (l, 1350, 1350, "the region map", &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_SIZE_MISMATCH);
  g_assert_cmpstr (error->message, ==, "The region map is 10×8 but the source expression is "
                   "1350×1350: repaint or resize it");
  g_clear_error (&error);
  g_assert_false (crease_labels_check (l, 10, 9, "the region map", NULL));
  crease_labels_free (l);
}

static void
test_histogram (void)
{
  CreaseLabels *l = crease_labels_new (4, 3);
  gsize counts[CREASE_MAX_REGIONS];

  l->data[0] = 255;
  l->data[1] = l->data[5] = l->data[11] = 3;
  crease_labels_histogram (l, counts);
  g_assert_cmpuint (counts[0], ==, 8);
  g_assert_cmpuint (counts[3], ==, 3);
  g_assert_cmpuint (counts[255], ==, 1);
  g_assert_cmpuint (counts[1], ==, 0);
  crease_labels_free (l);
}

/* Planes a·x + b·y: over a full w×h rectangle, P95 − P5 scales with the slope, so λ_r is
 * the ratio of the slopes. */
static void
test_lambdas (void)
{
  const int w = 40, h = 30;
  CreaseLabels *l = crease_labels_new (w, h);
  float *sn = g_new (float, w * h), *tn = g_new (float, w * h);
  g_autoptr (GPtrArray) warnings = g_ptr_array_new_with_free_func (g_free);
  double lambda[CREASE_MAX_REGIONS];
  float *vals = g_new (float, w * h);
  double ce_s1, ce_t1;
  int n1 = 0;

  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        int i = y * w + x;

        l->data[i] = x < 20 ? 1 : (y < 10 ? 0 : 4);
        sn[i] = 2.0f * x + 0.5f * y;
        tn[i] = l->data[i] == 4 ? 100.0f + 0.3f * (2.0f * x + 0.5f * y)
                                : 6.0f * x + 1.5f * y;   /* region 1: 3 × sn */
      }
  /* Region 4 gets a flat source neutral: no contrast, λ = 1 plus a warning. */
  for (int i = 0; i < w * h; i++)
    if (l->data[i] == 4)
      sn[i] = 77.25f;

  crease_region_lambdas (l, sn, tn, lambda, warnings);
  g_assert_cmpfloat_with_epsilon (lambda[1], 3.0, 1e-6);
  g_assert_cmpfloat (lambda[4], ==, 1.0);
  g_assert_cmpfloat (lambda[2], ==, 1.0);
  g_assert_cmpfloat (lambda[0], ==, 1.0);
  g_assert_cmpuint (warnings->len, ==, 1);
  g_assert_nonnull (strstr (g_ptr_array_index (warnings, 0), "region 4"));

  /* Independent check of region 1 against sorting-free percentiles of its own values. */
  for (int i = 0; i < w * h; i++)
    if (l->data[i] == 1)
      vals[n1++] = sn[i];
  ce_s1 = crease_percentile (vals, n1, 95) - crease_percentile (vals, n1, 5);
  n1 = 0;
  for (int i = 0; i < w * h; i++)
    if (l->data[i] == 1)
      vals[n1++] = tn[i];
  ce_t1 = crease_percentile (vals, n1, 95) - crease_percentile (vals, n1, 5);
  g_assert_cmpfloat_with_epsilon (lambda[1], ce_t1 / ce_s1, 1e-12);

  /* Contrast in sn just above 1 grey level: λ is the ratio, no warning. */
  for (int y = 0; y < h; y++)
    for (int x = 20; x < w; x++)
      if (l->data[y * w + x] == 4)
        {
          sn[y * w + x] = 0.07f * x;    /* P95 − P5 = 0.07 · 17.1 ≈ 1.2 */
          tn[y * w + x] = 0.7f * x;
        }
  g_ptr_array_set_size (warnings, 0);
  crease_region_lambdas (l, sn, tn, lambda, warnings);
  g_assert_cmpuint (warnings->len, ==, 0);
  g_assert_cmpfloat_with_epsilon (lambda[4], 10.0, 1e-4);

  g_free (vals);
  g_free (sn);
  g_free (tn);
  crease_labels_free (l);
}

static void
test_lambda_map (void)
{
  const int w = 13, h = 1;
  CreaseLabels *l = crease_labels_new (w, h);
  double lambda[CREASE_MAX_REGIONS];
  float dist[13], out[13];

  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    lambda[r] = 1.0;
  lambda[2] = 2.5;
  for (int x = 0; x < w; x++)
    {
      l->data[x] = x == 0 ? 0 : 2;
      dist[x] = x == 0 ? 0.0f : (float) x;   /* d = 1..12, as if given */
    }

  crease_lambda_map (l, dist, lambda, 5.0, out);
  g_assert_cmpfloat (out[0], ==, 0.0f);
  for (int x = 1; x < w; x++)
    {
      double want = x <= 5 ? 2.5 * sin (G_PI / 2.0 * x / 5.0) : 2.5;

      g_assert_cmpfloat_with_epsilon (out[x], want, 1e-6);
    }
  g_assert_cmpfloat_with_epsilon (out[5], 2.5, 1e-6);
  g_assert_cmpfloat_with_epsilon (out[1], 2.5 * 0.30901699437494745, 1e-6);

  crease_lambda_map (l, dist, lambda, 0.0, out);
  g_assert_cmpfloat (out[0], ==, 0.0f);
  for (int x = 1; x < w; x++)
    g_assert_cmpfloat (out[x], ==, 2.5f);
  crease_labels_free (l);
}

/* On the real maps, where brute force is too slow, every d is checked locally: d² is an
 * integer, some "not in" pixel (or the outside) lies at exactly d and none closer. */
static void
check_edt_local (const CreaseLabels *l, const float *dist)
{
  for (int y = 0; y < l->height; y++)
    for (int x = 0; x < l->width; x++)
      {
        gsize i = (gsize) y * l->width + x;
        guint8 r = l->data[i];
        int d2, rad, e, best;

        if (r == 0)
          {
            g_assert_cmpfloat (dist[i], ==, 0.0f);
            continue;
          }
        d2 = (int) lrint ((double) dist[i] * dist[i]);
        g_assert_cmpfloat_with_epsilon (dist[i], sqrt (d2), 1e-4);
        e = MIN (MIN (x + 1, y + 1), MIN (l->width - x, l->height - y));
        best = e * e;
        rad = (int) ceil (dist[i]);
        for (int qy = MAX (0, y - rad); qy <= MIN (l->height - 1, y + rad); qy++)
          for (int qx = MAX (0, x - rad); qx <= MIN (l->width - 1, x + rad); qx++)
            if (l->data[(gsize) qy * l->width + qx] != r)
              best = MIN (best, (qx - x) * (qx - x) + (qy - y) * (qy - y));
        if (best != d2)
          g_error ("EDT at (%d, %d): got d² = %d, want %d", x, y, d2, best);
      }
}

static void
test_edt_real (void)
{
  g_autofree char *dir = g_build_filename (test_faces_dir (), "smiling", NULL);
  g_autoptr (GError) open_error = NULL;
  g_autoptr (GDir) listing = g_dir_open (dir, 0, &open_error);
  const char *name;
  int checked = 0;

  g_assert_no_error (open_error);
  while ((name = g_dir_read_name (listing)) != NULL && checked < 4)
    {
      g_autofree char *path = NULL;
      g_autoptr (GError) error = NULL;
      CreaseLabels *l;
      float *dist;

      if (!g_str_has_suffix (name, ".labels.png"))
        continue;
      path = g_build_filename (dir, name, NULL);
      l = crease_labels_load (path, &error);
      g_assert_no_error (error);
      g_assert_nonnull (l);
      dist = g_new (float, (gsize) l->width * l->height);
      crease_distance_transform (l, dist);
      check_edt_local (l, dist);
      g_free (dist);
      crease_labels_free (l);
      checked++;
    }
  g_assert_cmpint (checked, ==, 4);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/regions/edt/hand", test_edt_hand);
  g_test_add_func ("/regions/percentile-pair", test_percentile_pair);
  g_test_add_func ("/regions/edt/random", test_edt_random);
  g_test_add_func ("/regions/edt/real", test_edt_real);
  g_test_add_func ("/regions/percentile/hand", test_percentile);
  g_test_add_func ("/regions/percentile/random", test_percentile_random);
  g_test_add_func ("/regions/check", test_check);
  g_test_add_func ("/regions/histogram", test_histogram);
  g_test_add_func ("/regions/lambdas", test_lambdas);
  g_test_add_func ("/regions/lambda-map", test_lambda_map);
  return g_test_run ();
}
