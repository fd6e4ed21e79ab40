/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §6: separable Gaussian blur and the Expression Ratio Image baseline. */
#include "config.h"

#include <math.h>
#include <string.h>

#ifdef __SSE2__
#include <emmintrin.h>
#endif
/* Eight lanes where the processor has AVX2, chosen at run time (as crease-folds.c's). */
#if defined(__x86_64__) && defined(__GNUC__)
#define BLUR_AVX2 1
#include <immintrin.h>
#endif

#include "crease-eri.h"
#include "crease-parallel.h"
#include "crease-regions.h"

/* doc/algorithm.md §6, a choice: we clamp σ to this (a kernel radius of 4000 pixels), so that
 * σ = inf from a command line or project file stays finite in time and memory. */
#define MAX_SIGMA 1000.0

/* Returns (transfer full) the normalised half kernel w[0..radius], w[k] for offsets ±k. */
static float *
gaussian_kernel (double sigma, int *radius)
{
  int r;
  double *w;
  float *wf;
  double sum = 0.0;

  sigma = MIN (sigma, MAX_SIGMA);
  r = (int) ceil (4.0 * sigma);
  w = g_new (double, r + 1);
  wf = g_new (float, r + 1);
  for (int k = 0; k <= r; k++)
    {
      /* k = 0 apart: a σ so small that 2σ² underflows would make it 0/0. */
      w[k] = k == 0 ? 1.0 : exp (-(double) k * k / (2.0 * sigma * sigma));
      sum += k == 0 ? w[k] : 2.0 * w[k];
    }
  for (int k = 0; k <= r; k++)
    wf[k] = (float) (w[k] / sum);
  g_free (w);
  *radius = r;
  return wf;
}

static inline int
clamp_index (int i, int n)
{
  return i < 0 ? 0 : i >= n ? n - 1 : i;
}

/* One row of a symmetric convolution: dst[x] = w[0] · c[x], then + w[k] · (lo[k][x] +
 * hi[k][x]) for k = 1 … radius, in that order. Each pixel's sum is kept in a register
 * over the taps (not stored and loaded again at every tap), a block of pixels at a time:
 * the same products and sums in the same order, nothing fused, so the same value to the
 * bit whatever the lanes, and whatever row or block a pixel falls in. */
typedef struct {
  const float *w;
  int radius;
  const float *centre;
  const float *const *lo, *const *hi;   /* [1 … radius] */
} Taps;

static inline float
tap_sum (const Taps *t, int x)
{
  float s = t->w[0] * t->centre[x];

  for (int k = 1; k <= t->radius; k++)
    s += t->w[k] * (t->lo[k][x] + t->hi[k][x]);
  return s;
}

#ifdef __SSE2__
/* The pixels [@x, @n) of the row, four blocks of four lanes at a time (four sums in
 * flight at each tap), then one block; returns where it stopped. */
static int
convolve_sse2 (const Taps *t, float *dst, int x, int n)
{

  for (; x + 16 <= n; x += 16)
    {
      __m128 w0 = _mm_set1_ps (t->w[0]);
      __m128 s0 = _mm_mul_ps (w0, _mm_loadu_ps (t->centre + x));
      __m128 s1 = _mm_mul_ps (w0, _mm_loadu_ps (t->centre + x + 4));
      __m128 s2 = _mm_mul_ps (w0, _mm_loadu_ps (t->centre + x + 8));
      __m128 s3 = _mm_mul_ps (w0, _mm_loadu_ps (t->centre + x + 12));

      for (int k = 1; k <= t->radius; k++)
        {
          __m128 wk = _mm_set1_ps (t->w[k]);
          const float *a = t->lo[k] + x, *b = t->hi[k] + x;

          s0 = _mm_add_ps (s0, _mm_mul_ps (wk, _mm_add_ps (_mm_loadu_ps (a), _mm_loadu_ps (b))));
          s1 = _mm_add_ps (s1, _mm_mul_ps (wk, _mm_add_ps (_mm_loadu_ps (a + 4),
                                                           _mm_loadu_ps (b + 4))));
          s2 = _mm_add_ps (s2, _mm_mul_ps (wk, _mm_add_ps (_mm_loadu_ps (a + 8),
                                                           _mm_loadu_ps (b + 8))));
          s3 = _mm_add_ps (s3, _mm_mul_ps (wk, _mm_add_ps (_mm_loadu_ps (a + 12),
                                                           _mm_loadu_ps (b + 12))));
        }
      _mm_storeu_ps (dst + x, s0);
      _mm_storeu_ps (dst + x + 4, s1);
      _mm_storeu_ps (dst + x + 8, s2);
      _mm_storeu_ps (dst + x + 12, s3);
    }
  for (; x + 4 <= n; x += 4)
    {
      __m128 s = _mm_mul_ps (_mm_set1_ps (t->w[0]), _mm_loadu_ps (t->centre + x));

      for (int k = 1; k <= t->radius; k++)
        s = _mm_add_ps (s, _mm_mul_ps (_mm_set1_ps (t->w[k]),
                                       _mm_add_ps (_mm_loadu_ps (t->lo[k] + x),
                                                   _mm_loadu_ps (t->hi[k] + x))));
      _mm_storeu_ps (dst + x, s);
    }
  return x;
}
#endif

#ifdef BLUR_AVX2
/* convolve_sse2() on eight lanes: AVX2 without FMA, so each lane's sum is rounded alike. */
__attribute__ ((target ("avx2"))) static int
convolve_avx2 (const Taps *t, float *dst, int x, int n)
{

  for (; x + 32 <= n; x += 32)
    {
      __m256 w0 = _mm256_set1_ps (t->w[0]);
      __m256 s0 = _mm256_mul_ps (w0, _mm256_loadu_ps (t->centre + x));
      __m256 s1 = _mm256_mul_ps (w0, _mm256_loadu_ps (t->centre + x + 8));
      __m256 s2 = _mm256_mul_ps (w0, _mm256_loadu_ps (t->centre + x + 16));
      __m256 s3 = _mm256_mul_ps (w0, _mm256_loadu_ps (t->centre + x + 24));

      for (int k = 1; k <= t->radius; k++)
        {
          __m256 wk = _mm256_set1_ps (t->w[k]);
          const float *a = t->lo[k] + x, *b = t->hi[k] + x;

          s0 = _mm256_add_ps (s0, _mm256_mul_ps (wk, _mm256_add_ps (_mm256_loadu_ps (a),
                                                                    _mm256_loadu_ps (b))));
          s1 = _mm256_add_ps (s1, _mm256_mul_ps (wk, _mm256_add_ps (_mm256_loadu_ps (a + 8),
                                                                    _mm256_loadu_ps (b + 8))));
          s2 = _mm256_add_ps (s2, _mm256_mul_ps (wk, _mm256_add_ps (_mm256_loadu_ps (a + 16),
                                                                    _mm256_loadu_ps (b + 16))));
          s3 = _mm256_add_ps (s3, _mm256_mul_ps (wk, _mm256_add_ps (_mm256_loadu_ps (a + 24),
                                                                    _mm256_loadu_ps (b + 24))));
        }
      _mm256_storeu_ps (dst + x, s0);
      _mm256_storeu_ps (dst + x + 8, s1);
      _mm256_storeu_ps (dst + x + 16, s2);
      _mm256_storeu_ps (dst + x + 24, s3);
    }
  for (; x + 8 <= n; x += 8)
    {
      __m256 s = _mm256_mul_ps (_mm256_set1_ps (t->w[0]), _mm256_loadu_ps (t->centre + x));

      for (int k = 1; k <= t->radius; k++)
        s = _mm256_add_ps (s, _mm256_mul_ps (_mm256_set1_ps (t->w[k]),
                                             _mm256_add_ps (_mm256_loadu_ps (t->lo[k] + x),
                                                            _mm256_loadu_ps (t->hi[k] + x))));
      _mm256_storeu_ps (dst + x, s);
    }
  return x;
}
#endif

static void
convolve_row (const Taps *t, gboolean avx2, float *dst, int n)
{
  int x = 0;

#ifdef BLUR_AVX2
  if (avx2)
    x = convolve_avx2 (t, dst, x, n);
#endif
#ifdef __SSE2__
  x = convolve_sse2 (t, dst, x, n);
#endif
  (void) avx2;
  for (; x < n; x++)
    dst[x] = tap_sum (t, x);
}

/* A kernel and scratch space for blurring one box. */
typedef struct {
  float *w;         /* the half kernel */
  int radius;
  float *tmp;       /* MIN (box height + 2 radius, height) * box width */
  float *pad;       /* box width + 2 radius */
  gboolean avx2;
} Blur;

static void
blur_init (Blur *b, double sigma, const CreaseBox *box, int height)
{
  gsize rw = box->x1 - box->x0 + 1, rh = box->y1 - box->y0 + 1;

  b->w = gaussian_kernel (sigma, &b->radius);
  b->tmp = g_new (float, MIN (rh + 2 * b->radius, (gsize) height) * rw);
  b->pad = g_new (float, rw + 2 * b->radius);
  b->avx2 = FALSE;
#ifdef BLUR_AVX2
  /* CREASE_FOLDS_LANES=4 keeps the SSE2 lanes, so that the tests check both. */
  b->avx2 = __builtin_cpu_supports ("avx2") && g_strcmp0 (g_getenv ("CREASE_FOLDS_LANES"), "4") != 0;
#endif
}

static void
blur_clear (Blur *b)
{
  g_free (b->w);
  g_free (b->tmp);
  g_free (b->pad);
}

/* The horizontal pass of blur_box() over rows [@y0, @y1] of @in, into @tmp (its row
 * @ty0 first), with @pad as scratch. */
static void
blur_rows (const float *in, int width, const Blur *b, const CreaseBox *box, int ty0, int y0,
           int y1, float *tmp, float *pad)
{
  int radius = b->radius, rw = box->x1 - box->x0 + 1;
  int lo = box->x0 - radius, hi = box->x1 + radius;
  int in0 = MAX (lo, 0), in1 = MIN (hi, width - 1);
  g_autofree const float **at = g_new (const float *, 2 * (radius + 1));
  Taps t = { b->w, radius, pad + radius, at, at + radius + 1 };

  for (int k = 1; k <= radius; k++)
    {
      at[k] = pad + radius - k;
      at[radius + 1 + k] = pad + radius + k;
    }
  for (int y = y0; y <= y1; y++)
    {
      const float *src = in + (gsize) y * width;

      /* The row from lo to hi, replicated beyond the border. */
      for (int x = lo; x < in0; x++)
        pad[x - lo] = src[0];
      memcpy (pad + (in0 - lo), src + in0, (gsize) (in1 - in0 + 1) * sizeof (float));
      for (int x = in1 + 1; x <= hi; x++)
        pad[x - lo] = src[width - 1];
      convolve_row (&t, b->avx2, tmp + (gsize) (y - ty0) * rw, rw);
    }
}

/* The vertical pass of blur_box() for its output rows [@y0, @y1], a row at a time so that
 * the inner loop runs along memory; @out holds the box's first row, rows @stride apart. */
static void
blur_columns (const float *tmp, int height, const Blur *b, const CreaseBox *box, int ty0,
              int y0, int y1, float *out, gsize stride)
{
  int radius = b->radius, rw = box->x1 - box->x0 + 1;
  g_autofree const float **at = g_new (const float *, 2 * (radius + 1));
  Taps t = { b->w, radius, NULL, at, at + radius + 1 };

  for (int y = y0; y <= y1; y++)
    {
      t.centre = tmp + (gsize) (y - ty0) * rw;
      for (int k = 1; k <= radius; k++)
        {
          at[k] = tmp + (gsize) (clamp_index (y - k, height) - ty0) * rw;
          at[radius + 1 + k] = tmp + (gsize) (clamp_index (y + k, height) - ty0) * rw;
        }
      convolve_row (&t, b->avx2, out + (gsize) (y - box->y0) * stride, rw);
    }
}

/* The blur of @in at the pixels of @box only, into @out (row stride = box width). Every
 * value is computed exactly as a full-image blur computes it, so restricting the work
 * to a box changes no result. */
static void
blur_box (const float *in, int width, int height, const Blur *b, const CreaseBox *box,
          float *out)
{
  int ty0 = MAX (0, box->y0 - b->radius), ty1 = MIN (height - 1, box->y1 + b->radius);

  blur_rows (in, width, b, box, ty0, ty0, ty1, b->tmp, b->pad);
  blur_columns (b->tmp, height, b, box, ty0, box->y0, box->y1, out, box->x1 - box->x0 + 1);
}

typedef struct {
  const float *in;
  float *out;
  int width, height;
  const Blur *b;
  const CreaseBox *box;
  int ty0, ty1;     /* the rows of the horizontal pass */
} WholeBlur;

static void
band_of (guint index, guint n, int height, int *y0, int *y1)
{
  *y0 = (int) ((gint64) height * index / n);
  *y1 = (int) ((gint64) height * (index + 1) / n) - 1;
}

static void
whole_rows (guint index, guint n, gpointer data)
{
  const WholeBlur *j = data;
  g_autofree float *pad = g_new (float, j->box->x1 - j->box->x0 + 1 + 2 * j->b->radius);
  int y0, y1;

  band_of (index, n, j->ty1 - j->ty0 + 1, &y0, &y1);
  blur_rows (j->in, j->width, j->b, j->box, j->ty0, j->ty0 + y0, j->ty0 + y1, j->b->tmp, pad);
}

static void
whole_columns (guint index, guint n, gpointer data)
{
  const WholeBlur *j = data;
  int y0, y1;

  band_of (index, n, j->box->y1 - j->box->y0 + 1, &y0, &y1);
  blur_columns (j->b->tmp, j->height, j->b, j->box, j->ty0, j->box->y0 + y0, j->box->y0 + y1,
                j->out + (gsize) j->box->y0 * j->width + j->box->x0, j->width);
}

void
crease_gaussian_blur (const float *in, float *out, int width, int height, double sigma)
{
  CreaseBox all = { 0, 0, width - 1, height - 1 };
  guint chunks = MIN ((guint) height, 4 * crease_parallel_chunks ((gsize) width * height));
  Blur b;

  g_return_if_fail (in != NULL && out != NULL && in != out);
  g_return_if_fail (width > 0 && height > 0);
  g_return_if_fail (sigma >= 0.0);

  if (sigma == 0.0)
    {
      memcpy (out, in, (gsize) width * height * sizeof (float));
      return;
    }
  if (chunks > 4)
    {
      crease_gaussian_blur_part (in, out, width, height, sigma, &all);
      return;
    }
  blur_init (&b, sigma, &all, height);
  blur_box (in, width, height, &b, &all, out);
  blur_clear (&b);
}

void
crease_gaussian_blur_part (const float *in, float *out, int width, int height, double sigma,
                           const CreaseBox *part)
{
  WholeBlur job = { in, out, width, height, NULL, part, 0, 0 };
  guint chunks;
  Blur b;

  g_return_if_fail (in != NULL && out != NULL && in != out && part != NULL);
  g_return_if_fail (part->x0 >= 0 && part->y0 >= 0 && part->x1 < width && part->y1 < height);
  g_return_if_fail (sigma > 0.0);
  if (crease_box_empty (part))
    return;
  blur_init (&b, sigma, part, height);
  job.b = &b;
  job.ty0 = MAX (0, part->y0 - b.radius);
  job.ty1 = MIN (height - 1, part->y1 + b.radius);
  /* More bands than threads, so that a thread slowed by other work takes fewer. Each
   * value is computed as blur_box() computes it, so the bands change no result. */
  chunks = MIN ((guint) (part->y1 - part->y0 + 1),
                4 * crease_parallel_chunks ((gsize) (part->x1 - part->x0 + 1)
                                            * (job.ty1 - job.ty0 + 1)));
  crease_parallel_for (chunks, whole_rows, &job);
  crease_parallel_for (chunks, whole_columns, &job);
  blur_clear (&b);
}

/* ERI on the pixels of label @r (all of BM when @r is 0) inside @box; @sigma > 0 blurs.
 * With @tn NULL, the ratio itself is written (crease_ratio ()). */
static void
eri_box (const CreaseLabels *labels, int r, const CreaseBox *box, const float *sn,
         const float *se, const float *tn, double sigma, double epsilon, float *y_out)
{
  int width = labels->width, rw = box->x1 - box->x0 + 1, rh = box->y1 - box->y0 + 1;
  float *bsn = g_new (float, (gsize) rw * rh), *bse = g_new (float, (gsize) rw * rh);

  if (sigma > 0.0)
    {
      Blur b;

      blur_init (&b, sigma, box, labels->height);
      blur_box (sn, width, labels->height, &b, box, bsn);
      blur_box (se, width, labels->height, &b, box, bse);
      blur_clear (&b);
    }
  else
    for (int y = 0; y < rh; y++)
      {
        gsize from = (gsize) (box->y0 + y) * width + box->x0;

        memcpy (bsn + (gsize) y * rw, sn + from, rw * sizeof (float));
        memcpy (bse + (gsize) y * rw, se + from, rw * sizeof (float));
      }

  for (int y = 0; y < rh; y++)
    {
      gsize base = (gsize) (box->y0 + y) * width + box->x0;
      const guint8 *row = labels->data + base;
      int x = crease_next_nonzero (row, 0, rw);

      while (x < rw)
        {
          int end = crease_run_end (row, x, rw);

          if (r == 0 || row[x] == r)
            for (int i = x; i < end; i++)
              {
                gsize j = (gsize) y * rw + i;
                double den = bsn[j] + epsilon;

                /* doc/algorithm.md §6: on a zero denominator (ε = 0 on black) we keep tn. */
                if (den != 0.0 && tn)
                  y_out[base + i] = (float) (tn[base + i] * ((bse[j] + epsilon) / den));
                else if (den != 0.0)
                  y_out[base + i] = (float) ((bse[j] + epsilon) / den);
              }
          x = crease_next_nonzero (row, end, rw);
        }
    }
  g_free (bsn);
  g_free (bse);
}

/* Fills @y_out on BM: the ERI of @tn, or the ratio itself when @tn is NULL. */
static void
eri_regions (const CreaseLabels *labels, const float *sn, const float *se, const float *tn,
             double sigma, double epsilon, float *y_out)
{
  CreaseBox boxes[CREASE_MAX_REGIONS], all;
  gsize sum = 0;

  crease_labels_boxes (labels, boxes, &all);
  if (crease_box_empty (&all))
    return;

  /* Only BM needs the smoothed planes: blur each region's box, or BM's box when the
   * regions' boxes overlap so much that they add up to more. */
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    sum += crease_box_area (&boxes[r]);
  if (sum > crease_box_area (&all))
    eri_box (labels, 0, &all, sn, se, tn, sigma, epsilon, y_out);
  else
    for (int r = 1; r < CREASE_MAX_REGIONS; r++)
      if (!crease_box_empty (&boxes[r]))
        eri_box (labels, r, &boxes[r], sn, se, tn, sigma, epsilon, y_out);
}

void
crease_eri (const CreaseLabels *labels, const float *sn, const float *se, const float *tn,
            double sigma, double epsilon, float *y_out)
{
  g_return_if_fail (labels != NULL && sn != NULL && se != NULL && tn != NULL);
  g_return_if_fail (y_out != NULL);

  memcpy (y_out, tn, (gsize) labels->width * labels->height * sizeof (float));
  g_return_if_fail (sigma >= 0.0);
  eri_regions (labels, sn, se, tn, sigma, epsilon, y_out);
}

void
crease_ratio (const CreaseLabels *labels, const float *sn, const float *se, double sigma,
              double epsilon, float *ratio)
{
  gsize n;

  g_return_if_fail (labels != NULL && sn != NULL && se != NULL && ratio != NULL);
  g_return_if_fail (sigma >= 0.0);

  n = (gsize) labels->width * labels->height;
  for (gsize i = 0; i < n; i++)
    ratio[i] = 1.0f;
  eri_regions (labels, sn, se, NULL, sigma, epsilon, ratio);
}
