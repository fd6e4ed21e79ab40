/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §5a: D_folds, the fold-shaped part of D_src: its band smoothed along the
 * stripes the structure tensor finds, kept where that smoothing keeps its energy. */
#include "config.h"

#include <math.h>
#include <string.h>

#ifdef __SSE2__
#include <emmintrin.h>
#endif
/* Eight lanes where the processor has AVX2, chosen at run time; the build's own target
 * stays the baseline. */
#if defined(__x86_64__) && defined(__GNUC__)
#define ALONG_AVX2 1
#include <immintrin.h>
#endif

#include "crease-eri.h"
#include "crease-folds.h"
#include "crease-labels.h"
#include "crease-parallel.h"
#include "crease-plane.h"

/* Scales measured on the London photos (IOD about 250 px on their te grids) and chosen
 * with the probe of tests/method/test-folds.c; doc/algorithm.md §5a gives the sweep. */
void
crease_folds_params_init (CreaseFoldsParams *params)
{
  params->smooth_iod = 0.04;
  params->gradient_iod = 0.008;
  params->tensor_iod = 0.02;
  params->along_iod = 0.04;
  params->keep_lo = 0.15;
  params->keep_hi = 0.4;
}

/* The planes of one filtering, each box width × height; the scratch planes change
 * meaning from step to step (see where they are written). */
typedef struct {
  int w, h;
  double sigma_l, sigma_g, rho, sigma_a;
  const CreaseFoldsParams *params;
  const guint8 *need;   /* where the direction and S are needed (box-sized), or NULL: all */
  /* With need: the boxes each blur's output is read on (see blur_parts()) */
  gboolean parts;
  CreaseBox gate, energies, tensor, products, gradient, smooth_on;
  float *box, *smooth, *band, *ax, *ay, *t[4];
} Folds;

/* A blur of the filter, on the whole box, or with need on @part alone (each value the
 * same to the bit). */
static void
blur (const Folds *f, const float *in, float *out, double sigma, const CreaseBox *part)
{
  if (f->parts && sigma > 0.0)
    crease_gaussian_blur_part (in, out, f->w, f->h, sigma, part);
  else
    crease_gaussian_blur (in, out, f->w, f->h, sigma);
}

/* The pixels [*i0, *i1) of piece @index out of @n. */
static void
span_of (const Folds *f, guint index, guint n, gsize *i0, gsize *i1)
{
  gsize total = (gsize) f->w * f->h;

  *i0 = total * index / n;
  *i1 = total * (index + 1) / n;
}

/* Every pixel is computed alone in the steps below, so cutting them into pieces changes
 * no value; more pieces than threads, so that a thread slowed by other work takes fewer. */
static void
per_pixel (const Folds *f, CreaseParallelFunc func)
{
  crease_parallel_for (4 * crease_parallel_chunks ((gsize) f->w * f->h), func, (gpointer) f);
}

/* The rows [*y0, *y1) of piece @index out of @n of @part (with need; else of the whole
 * box), and its columns [*x0, *x1). */
static void
part_of (const Folds *f, const CreaseBox *part, guint index, guint n, int *y0, int *y1,
         int *x0, int *x1)
{
  CreaseBox b = f->parts ? *part : (CreaseBox) { 0, 0, f->w - 1, f->h - 1 };
  int h = b.y1 - b.y0 + 1;

  *y0 = b.y0 + (int) ((gint64) h * index / n);
  *y1 = b.y0 + (int) ((gint64) h * (index + 1) / n);
  *x0 = b.x0;
  *x1 = b.x1 + 1;
}

static void
band_job (guint index, guint n, gpointer data)
{
  const Folds *f = data;
  int y0, y1, x0, x1;

  part_of (f, &f->smooth_on, index, n, &y0, &y1, &x0, &x1);
  for (int y = y0; y < y1; y++)
    for (gsize i = (gsize) y * f->w + x0; i < (gsize) y * f->w + x1; i++)
      f->band[i] = f->box[i] - f->smooth[i];
}

/* Central differences of t[0] (the blurred band), the border pixel repeated beyond the
 * border, and their outer products into t[1..3]. */
static void
gradient_job (guint index, guint n, gpointer data)
{
  const Folds *f = data;
  const float *g = f->t[0];
  float *jxx = f->t[1], *jxy = f->t[2], *jyy = f->t[3];
  int w = f->w, h = f->h, y0, y1, x0, x1;

  part_of (f, &f->products, index, n, &y0, &y1, &x0, &x1);
  for (int y = y0; y < y1; y++)
    {
      const float *row = g + (gsize) y * w;
      const float *up = g + (gsize) MAX (y - 1, 0) * w, *down = g + (gsize) MIN (y + 1, h - 1) * w;

      for (int x = x0; x < x1; x++)
        {
          gsize i = (gsize) y * w + x;
          float gx = 0.5f * (row[MIN (x + 1, w - 1)] - row[MAX (x - 1, 0)]);
          float gy = 0.5f * (down[x] - up[x]);

          jxx[i] = gx * gx;
          jxy[i] = gx * gy;
          jyy[i] = gy * gy;
        }
    }
}

/* The stripes run across the dominant gradient's direction of the blurred tensor
 * (t[0], t[1], t[2] = Jxx, Jxy, Jyy). */
static void
direction_job (guint index, guint n, gpointer data)
{
  const Folds *f = data;
  const float *jxx = f->t[0], *jxy = f->t[1], *jyy = f->t[2];
  gsize i0, i1;

  span_of (f, index, n, &i0, &i1);
  for (gsize i = i0; i < i1; i++)
    {
      double theta;

      if (f->need && !f->need[i])
        {
          f->ax[i] = f->ay[i] = 0.0f;
          continue;
        }
      theta = 0.5 * atan2 (2.0 * jxy[i], jxx[i] - jyy[i]);
      /* NaN input near (a preview's D_src outside its area) leaves no direction: no
       * smoothing, for a NaN step would sample far outside the plane. */
      if (isnan (theta))
        {
          f->ax[i] = f->ay[i] = 0.0f;
          continue;
        }
      f->ax[i] = (float) -sin (theta);
      f->ay[i] = (float) cos (theta);
    }
}

/* The structure tensor of the band (blurred by σ_g, then its outer products by ρ): per
 * pixel the unit direction (ax, ay) along the local stripes, across the mean gradient. */
static void
orientation (Folds *f)
{
  blur (f, f->band, f->t[0], f->sigma_g, &f->gradient);
  per_pixel (f, gradient_job);
  blur (f, f->t[1], f->t[0], f->rho, &f->tensor);
  blur (f, f->t[2], f->t[1], f->rho, &f->tensor);
  blur (f, f->t[3], f->t[2], f->rho, &f->tensor);
  per_pixel (f, direction_job);
}

/* crease_plane_bilinearf() at a point whose clamps change nothing (0 <= x <= w - 2, the
 * same for y): the same arithmetic, so the same value to the bit, without the clamps or
 * the call. */
static inline float
bilinear_inside (const float *p, int w, float x, float y)
{
  int x0 = (int) x, y0 = (int) y;
  float fx = x - x0, fy = y - y0;
  const float *r0 = p + (gsize) y0 * w + x0, *r1 = r0 + w;

  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
}

static inline gboolean
inside (float x, float y, int w, int h)
{
  return x >= 0 && y >= 0 && x <= w - 2 && y <= h - 2;
}

/* @p at (@x, @y), clamped only where a clamp bites: the same value either way. */
static inline float
sample (const float *p, int w, int h, float x, float y)
{
  return inside (x, y, w, h) ? bilinear_inside (p, w, x, y) : crease_plane_bilinearf (p, w, h, x, y);
}

typedef struct {
  const float *band, *ax, *ay;
  const guint8 *need;   /* as Folds' */
  int w, h, radius;
  const double *kernel;
  double sum;
  float *out;
  gboolean avx2;
} Along;

/* One pixel's sum along its line; near the box's edges each sample is clamped only
 * where it has to be (sample()). */
static float
along_one (const Along *a, int x, int y, float dx, float dy)
{
  const float *band = a->band;
  const double *kernel = a->kernel;
  int w = a->w, h = a->h, radius = a->radius;
  double s = 0.0;

  /* k · d is monotonic in k, so the line's ends bound all of its points. */
  if (inside (x - radius * dx, y - radius * dy, w, h)
      && inside (x + radius * dx, y + radius * dy, w, h))
    for (int k = -radius; k <= radius; k++)
      s += kernel[k + radius] * bilinear_inside (band, w, x + k * dx, y + k * dy);
  else
    for (int k = -radius; k <= radius; k++)
      s += kernel[k + radius] * sample (band, w, h, x + k * dx, y + k * dy);
  return (float) (s / a->sum);
}

#ifdef __SSE2__
/* The four lanes' samples where some of them are clamped, as along_one() takes them. */
static __m128
edge_samples (const Along *a, __m128 px, __m128 py)
{
  float x[4], y[4], v[4];

  _mm_storeu_ps (x, px);
  _mm_storeu_ps (y, py);
  for (int l = 0; l < 4; l++)
    v[l] = sample (a->band, a->w, a->h, x[l], y[l]);
  return _mm_loadu_ps (v);
}

/* along_one() for the four pixels from (@x, @y) in the SSE2 registers: the same
 * operations in the same order on each lane (a product, then a sum: nothing fused), so
 * the same values to the bit. With @edge, each sample is first checked for a clamp. */
static void
along_four (const Along *a, int x, int y, __m128 dx, __m128 dy, gboolean edge, float *out)
{
  const float *band = a->band;
  int w = a->w;
  __m128 xf = _mm_add_ps (_mm_set1_ps ((float) x), _mm_set_ps (3.0f, 2.0f, 1.0f, 0.0f));
  __m128 yf = _mm_set1_ps ((float) y), one = _mm_set1_ps (1.0f), zero = _mm_setzero_ps ();
  __m128 right = _mm_set1_ps ((float) (w - 2)), bottom = _mm_set1_ps ((float) (a->h - 2));
  __m128d lo = _mm_setzero_pd (), hi = _mm_setzero_pd (), sum = _mm_set1_pd (a->sum);

  /* (float) x + 0..3 is exact, as (float) (x + 0..3) is: the grid is far below 2^24. */
  for (int k = -a->radius; k <= a->radius; k++)
    {
      __m128 kf = _mm_set1_ps ((float) k);
      __m128 px = _mm_add_ps (xf, _mm_mul_ps (kf, dx)), py = _mm_add_ps (yf, _mm_mul_ps (kf, dy));
      __m128i ix = _mm_cvttps_epi32 (px), iy = _mm_cvttps_epi32 (py);
      __m128 fx = _mm_sub_ps (px, _mm_cvtepi32_ps (ix)), fy = _mm_sub_ps (py, _mm_cvtepi32_ps (iy));
      int cx[4], cy[4];
      const float *r[4];
      __m128 top01, top23, bottom01, bottom23, gx, gy, value;
      __m128d kd = _mm_set1_pd (a->kernel[k + a->radius]);

      if (edge && _mm_movemask_ps (_mm_and_ps (_mm_and_ps (_mm_cmpge_ps (px, zero),
                                                           _mm_cmple_ps (px, right)),
                                               _mm_and_ps (_mm_cmpge_ps (py, zero),
                                                           _mm_cmple_ps (py, bottom))))
                      != 0xf)
        {
          value = edge_samples (a, px, py);
          lo = _mm_add_pd (lo, _mm_mul_pd (kd, _mm_cvtps_pd (value)));
          hi = _mm_add_pd (hi, _mm_mul_pd (kd, _mm_cvtps_pd (_mm_movehl_ps (value, value))));
          continue;
        }
      _mm_storeu_si128 ((__m128i *) cx, ix);
      _mm_storeu_si128 ((__m128i *) cy, iy);
      for (int l = 0; l < 4; l++)
        r[l] = band + (gsize) cy[l] * w + cx[l];
      /* each lane's two neighbours on a row in one load, then the lanes gathered */
      top01 = _mm_loadh_pi (_mm_loadl_pi (one, (const __m64 *) r[0]), (const __m64 *) r[1]);
      top23 = _mm_loadh_pi (_mm_loadl_pi (one, (const __m64 *) r[2]), (const __m64 *) r[3]);
      bottom01 = _mm_loadh_pi (_mm_loadl_pi (one, (const __m64 *) (r[0] + w)),
                               (const __m64 *) (r[1] + w));
      bottom23 = _mm_loadh_pi (_mm_loadl_pi (one, (const __m64 *) (r[2] + w)),
                               (const __m64 *) (r[3] + w));
      gx = _mm_sub_ps (one, fx);
      gy = _mm_sub_ps (one, fy);
      value = _mm_add_ps (
          _mm_mul_ps (gy, _mm_add_ps (_mm_mul_ps (gx, _mm_shuffle_ps (top01, top23, 0x88)),
                                      _mm_mul_ps (fx, _mm_shuffle_ps (top01, top23, 0xdd)))),
          _mm_mul_ps (fy, _mm_add_ps (_mm_mul_ps (gx, _mm_shuffle_ps (bottom01, bottom23, 0x88)),
                                      _mm_mul_ps (fx, _mm_shuffle_ps (bottom01, bottom23, 0xdd)))));
      lo = _mm_add_pd (lo, _mm_mul_pd (kd, _mm_cvtps_pd (value)));
      hi = _mm_add_pd (hi, _mm_mul_pd (kd, _mm_cvtps_pd (_mm_movehl_ps (value, value))));
    }
  _mm_storeu_ps (out, _mm_movelh_ps (_mm_cvtpd_ps (_mm_div_pd (lo, sum)),
                                     _mm_cvtpd_ps (_mm_div_pd (hi, sum))));
}

/* Whether the lines of the @n pixels from (@x, @y) all lie inside. */
static gboolean
all_inside (const Along *a, int x, int y, const float *dx, const float *dy, int n)
{
  for (int l = 0; l < n; l++)
    if (!inside (x + l - a->radius * dx[l], y - a->radius * dy[l], a->w, a->h)
        || !inside (x + l + a->radius * dx[l], y + a->radius * dy[l], a->w, a->h))
      return FALSE;
  return TRUE;
}
#endif

#ifdef ALONG_AVX2
/* The eight lanes' samples where some of them are clamped, as along_one() takes them. */
__attribute__ ((target ("avx2"))) static __m256
edge_samples8 (const Along *a, __m256 px, __m256 py)
{
  float x[8], y[8], v[8];

  _mm256_storeu_ps (x, px);
  _mm256_storeu_ps (y, py);
  for (int l = 0; l < 8; l++)
    v[l] = sample (a->band, a->w, a->h, x[l], y[l]);
  return _mm256_loadu_ps (v);
}

/* [0 1 4 5 | 2 3 6 7] of a shuffle of two gathers back into lane order. */
__attribute__ ((target ("avx2"))) static inline __m256
ordered (__m256 v)
{
  return _mm256_castpd_ps (_mm256_permute4x64_pd (_mm256_castps_pd (v), 0xd8));
}

/* along_four() on eight lanes, the samples gathered: AVX2 without FMA, so again each
 * lane takes along_one()'s products and sums, rounded alike. */
__attribute__ ((target ("avx2"))) static void
along_eight (const Along *a, int x, int y, const float *ax, const float *ay, gboolean edge,
             float *out)
{
  const float *band = a->band;
  int w = a->w;
  __m256 dx = _mm256_loadu_ps (ax), dy = _mm256_loadu_ps (ay);
  __m256 xf = _mm256_add_ps (_mm256_set1_ps ((float) x),
                             _mm256_setr_ps (0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f));
  __m256 yf = _mm256_set1_ps ((float) y), one = _mm256_set1_ps (1.0f), zero = _mm256_setzero_ps ();
  __m256 right = _mm256_set1_ps ((float) (w - 2)), bottom = _mm256_set1_ps ((float) (a->h - 2));
  __m256i stride = _mm256_set1_epi32 (w);
  __m256d lo = _mm256_setzero_pd (), hi = _mm256_setzero_pd (), sum = _mm256_set1_pd (a->sum);

  for (int k = -a->radius; k <= a->radius; k++)
    {
      __m256 kf = _mm256_set1_ps ((float) k);
      __m256 px = _mm256_add_ps (xf, _mm256_mul_ps (kf, dx));
      __m256 py = _mm256_add_ps (yf, _mm256_mul_ps (kf, dy));
      __m256d kd = _mm256_set1_pd (a->kernel[k + a->radius]);
      __m256 value;

      if (edge && _mm256_movemask_ps (_mm256_and_ps (
                      _mm256_and_ps (_mm256_cmp_ps (px, zero, _CMP_GE_OQ),
                                     _mm256_cmp_ps (px, right, _CMP_LE_OQ)),
                      _mm256_and_ps (_mm256_cmp_ps (py, zero, _CMP_GE_OQ),
                                     _mm256_cmp_ps (py, bottom, _CMP_LE_OQ))))
                      != 0xff)
        value = edge_samples8 (a, px, py);
      else
        {
          __m256i ix = _mm256_cvttps_epi32 (px), iy = _mm256_cvttps_epi32 (py);
          __m256 fx = _mm256_sub_ps (px, _mm256_cvtepi32_ps (ix));
          __m256 fy = _mm256_sub_ps (py, _mm256_cvtepi32_ps (iy));
          __m256i at = _mm256_add_epi32 (_mm256_mullo_epi32 (iy, stride), ix);
          __m256 gx = _mm256_sub_ps (one, fx), gy = _mm256_sub_ps (one, fy);
          /* each lane's two neighbours on a row as one 8-byte element: half the
           * elements a gather of single floats would fetch */
          __m128i at_lo = _mm256_castsi256_si128 (at), at_hi = _mm256_extracti128_si256 (at, 1);
          __m256 t0 = _mm256_castsi256_ps (_mm256_i32gather_epi64 ((const long long *) band, at_lo, 4));
          __m256 t1 = _mm256_castsi256_ps (_mm256_i32gather_epi64 ((const long long *) band, at_hi, 4));
          __m256 b0 = _mm256_castsi256_ps (_mm256_i32gather_epi64 ((const long long *) (band + w), at_lo, 4));
          __m256 b1 = _mm256_castsi256_ps (_mm256_i32gather_epi64 ((const long long *) (band + w), at_hi, 4));
          __m256 v00 = ordered (_mm256_shuffle_ps (t0, t1, 0x88));
          __m256 v01 = ordered (_mm256_shuffle_ps (t0, t1, 0xdd));
          __m256 v10 = ordered (_mm256_shuffle_ps (b0, b1, 0x88));
          __m256 v11 = ordered (_mm256_shuffle_ps (b0, b1, 0xdd));

          value = _mm256_add_ps (
              _mm256_mul_ps (gy, _mm256_add_ps (_mm256_mul_ps (gx, v00), _mm256_mul_ps (fx, v01))),
              _mm256_mul_ps (fy, _mm256_add_ps (_mm256_mul_ps (gx, v10), _mm256_mul_ps (fx, v11))));
        }
      lo = _mm256_add_pd (lo, _mm256_mul_pd (kd, _mm256_cvtps_pd (_mm256_castps256_ps128 (value))));
      hi = _mm256_add_pd (hi, _mm256_mul_pd (kd, _mm256_cvtps_pd (_mm256_extractf128_ps (value, 1))));
    }
  _mm_storeu_ps (out, _mm256_cvtpd_ps (_mm256_div_pd (lo, sum)));
  _mm_storeu_ps (out + 4, _mm256_cvtpd_ps (_mm256_div_pd (hi, sum)));
}

/* The pixels [@x, @end) of row @y, eight at a time; returns where it stopped. */
__attribute__ ((target ("avx2"))) static int
along_row_avx2 (const Along *a, int x, int end, int y, const float *ax, const float *ay,
                float *out)
{
  for (; x + 8 <= end; x += 8)
    along_eight (a, x, y, ax + x, ay + x, !all_inside (a, x, y, ax + x, ay + x, 8), out + x);
  return x;
}
#endif

/* The pixels [@x, @end) of row @y: the lanes, then one at a time. */
static void
along_span (const Along *a, int x, int end, int y)
{
  const float *ax = a->ax + (gsize) y * a->w, *ay = a->ay + (gsize) y * a->w;
  float *out = a->out + (gsize) y * a->w;

#ifdef ALONG_AVX2
  if (a->avx2)
    x = along_row_avx2 (a, x, end, y, ax, ay, out);
#endif
#ifdef __SSE2__
  for (; x + 4 <= end; x += 4)
    along_four (a, x, y, _mm_loadu_ps (ax + x), _mm_loadu_ps (ay + x),
                !all_inside (a, x, y, ax + x, ay + x, 4), out + x);
#endif
  for (; x < end; x++)
    out[x] = along_one (a, x, y, ax[x], ay[x]);
}

/* The rows of band @index out of @n; with a->need, only its runs, 0 elsewhere. */
static void
along_rows (guint index, guint n, gpointer data)
{
  const Along *a = data;
  int w = a->w, h = a->h;
  int y0 = (int) ((gint64) h * index / n), y1 = (int) ((gint64) h * (index + 1) / n);

  for (int y = y0; y < y1; y++)
    {
      const guint8 *need = a->need ? a->need + (gsize) y * w : NULL;
      float *out = a->out + (gsize) y * w;

      if (need == NULL)
        {
          along_span (a, 0, w, y);
          continue;
        }
      for (int x = 0; x < w;)
        {
          int end = x;

          while (end < w && need[end] == need[x])
            end++;
          if (need[x])
            along_span (a, x, end, y);
          else
            memset (out + x, 0, (gsize) (end - x) * sizeof (float));
          x = end;
        }
    }
}

/* S: @band smoothed along (ax, ay) by @sigma_a; each pixel on its own, so the rows are
 * shared among the pool's threads with no change to any value. */
static void
along (const float *band, const float *ax, const float *ay, const guint8 *need, int w, int h,
       double sigma_a, float *out)
{
  int radius = (int) ceil (3.0 * sigma_a);
  g_autofree double *kernel = g_new (double, 2 * radius + 1);
  Along a = { band, ax, ay, need, w, h, radius, kernel, 0.0, out, FALSE };

#ifdef ALONG_AVX2
  /* CREASE_FOLDS_LANES=4 keeps the SSE2 lanes, so that tests/method/test-folds-same.c
   * checks both on a processor with AVX2. */
  a.avx2 = __builtin_cpu_supports ("avx2") && g_strcmp0 (g_getenv ("CREASE_FOLDS_LANES"), "4") != 0;
#endif

  for (int k = -radius; k <= radius; k++)
    a.sum += kernel[k + radius] = sigma_a > 0.0 ? exp (-0.5 * k * k / (sigma_a * sigma_a))
                                                : (k == 0);
  /* More bands than threads, so that a thread slowed by other work takes fewer. */
  crease_parallel_for (4 * crease_parallel_chunks ((gsize) w * h), along_rows, &a);
}

static void
energy_job (guint index, guint n, gpointer data)
{
  const Folds *f = data;
  int y0, y1, x0, x1;

  part_of (f, &f->energies, index, n, &y0, &y1, &x0, &x1);
  for (int y = y0; y < y1; y++)
    for (gsize i = (gsize) y * f->w + x0; i < (gsize) y * f->w + x1; i++)
      {
        f->t[0][i] = f->band[i] * f->band[i];
        f->t[2][i] = f->t[3][i] * f->t[3][i];
      }
}

/* D_folds = L + w · S into the box plane, w through a smoothstep from lo to hi of
 * t[0] / (t[1] + floor), the energies of S and B. */
static void
combine_job (guint index, guint n, gpointer data)
{
  const Folds *f = data;
  const float *eb = f->t[1], *es = f->t[0], *s = f->t[3];
  double lo = f->params->keep_lo, span = MAX (f->params->keep_hi - f->params->keep_lo, 1e-6);
  int y0, y1, x0, x1;

  part_of (f, &f->gate, index, n, &y0, &y1, &x0, &x1);
  for (int y = y0; y < y1; y++)
    for (gsize i = (gsize) y * f->w + x0; i < (gsize) y * f->w + x1; i++)
      {
        /* A floor of 0.25 grey level²: flat skin keeps nothing. */
        double t = CLAMP ((es[i] / (eb[i] + 0.25) - lo) / span, 0.0, 1.0);
        float gate = (float) (t * t * (3.0 - 2.0 * t));

        f->box[i] = f->smooth[i] + gate * s[i];
      }
}

/* The gate: the share of the band's local energy that the smoothing along the stripes
 * (S, in t[3]) keeps (near 1 on a fold, the length of a texture's grain over the
 * smoothing's on texture), both energies averaged by ρ; then D_folds. */
static void
keep_gate (Folds *f)
{
  per_pixel (f, energy_job);
  blur (f, f->t[0], f->t[1], f->rho, &f->gate);
  blur (f, f->t[2], f->t[0], f->rho, &f->gate);
  per_pixel (f, combine_job);
}

/* How far the filter reads around a pixel it writes. */
static int
reach (double iod, const CreaseFoldsParams *params)
{
  double sigma_l = params->smooth_iod * iod, sigma_g = params->gradient_iod * iod;
  double rho = params->tensor_iod * iod, sigma_a = params->along_iod * iod;

  return (int) ceil (4.0 * MAX (sigma_l, rho + sigma_g) + 3.0 * sigma_a) + 2;
}

/* The box's edges lie on a grid of cells of a quarter IOD, so that a stroke that grows a
 * region moves the box only when the painted bounds cross into a new cell; a cold run
 * rounds the same way, so a D_folds kept for an unmoved box stays exact. */
static int
cell (double iod)
{
  return MAX (1, (int) ceil (0.25 * iod));
}

gboolean
crease_folds_box (const CreaseLabels *labels, double iod, const CreaseFoldsParams *params,
                  CreaseRect *box)
{
  int margin = reach (iod, params), c = cell (iod), x0, y0, x1, y1;
  CreaseRect painted;

  g_return_val_if_fail (labels != NULL && box != NULL, FALSE);
  if (!crease_labels_bounds (labels, &painted))
    return FALSE;
  x0 = MAX (0, (painted.x - margin) / c * c);
  y0 = MAX (0, (painted.y - margin) / c * c);
  x1 = MIN (labels->width, (painted.x + painted.width + margin + c - 1) / c * c);
  y1 = MIN (labels->height, (painted.y + painted.height + margin + c - 1) / c * c);
  *box = (CreaseRect) { x0, y0, x1 - x0, y1 - y0 };
  return TRUE;
}

void
crease_folds_filter (const float *d, int width, int height, const CreaseLabels *labels,
                     double iod, const CreaseFoldsParams *params, float *out)
{
  CreaseRect box;

  g_return_if_fail (labels != NULL);
  g_return_if_fail (labels->width == width && labels->height == height);
  crease_folds_filter_box (d, width, height,
                           crease_folds_box (labels, iod, params, &box) ? &box : NULL, iod,
                           params, out);
}

void
crease_folds_scratch_clear (CreaseFoldsScratch *scratch)
{
  g_clear_pointer (&scratch->planes, g_free);
  scratch->len = 0;
  g_clear_pointer (&scratch->need, g_free);
  scratch->need_len = 0;
  g_clear_pointer (&scratch->need_of, g_free);
}

/* Marks in @line (@n bytes, @stride apart) every pixel within @r of a marked one. */
static void
widen_line (guint8 *line, int n, gsize stride, int r)
{
  int last = -r - 1;

  for (int i = 0; i < n; i++)
    {
      if (line[i * stride] & 1)
        last = i;
      if (i - last <= r)
        line[i * stride] |= 2;
    }
  last = n + r + 1;
  for (int i = n - 1; i >= 0; i--)
    {
      if (line[i * stride] & 1)
        last = i;
      line[i * stride] = (line[i * stride] & 2) || last - i <= r;
    }
}

/* @need (the box's size): the painted pixels of @read inside @area, widened by @r along
 * rows, then along columns (a square of side 2 r + 1 around each). */
static void
needed_pixels (const CreaseLabels *read, const CreaseRect *area, int r, guint8 *need)
{
  int w = area->width, h = area->height;

  for (int y = 0; y < h; y++)
    {
      const guint8 *row = read->data + (gsize) (area->y + y) * read->width + area->x;

      for (int x = 0; x < w; x++)
        need[(gsize) y * w + x] = row[x] != 0;
      widen_line (need + (gsize) y * w, w, 1, r);
    }
  for (int x = 0; x < w; x++)
    widen_line (need + x, h, w, r);
}

/* Whether @scratch's need was made from the same pixels of @read on @area and @r; if
 * not, they are kept as what it is made from next. */
static gboolean
need_kept (CreaseFoldsScratch *scratch, const CreaseLabels *read, const CreaseRect *area, int r)
{
  gsize n = (gsize) area->width * area->height;
  gboolean same = scratch->need_of != NULL && scratch->need_r == r
                  && memcmp (&scratch->need_area, area, sizeof *area) == 0;

  if (scratch->need_of == NULL || scratch->need_area.width * scratch->need_area.height < (gint64) n)
    {
      g_free (scratch->need_of);
      scratch->need_of = g_malloc (n);
      same = FALSE;
    }
  for (int y = 0; y < area->height; y++)
    {
      const guint8 *row = read->data + (gsize) (area->y + y) * read->width + area->x;
      guint8 *kept = scratch->need_of + (gsize) y * area->width;

      if (same && memcmp (kept, row, area->width) != 0)
        same = FALSE;
      if (!same)
        memcpy (kept, row, area->width);
    }
  scratch->need_area = *area;
  scratch->need_r = r;
  return same;
}

/* The box of @read's painted pixels in @area, in its coordinates. */
static CreaseBox
painted_box (const CreaseLabels *read, const CreaseRect *area)
{
  CreaseBox bm = { area->width, area->height, -1, -1 };

  for (int y = 0; y < area->height; y++)
    {
      const guint8 *row = read->data + (gsize) (area->y + y) * read->width + area->x;

      for (int x = 0; x < area->width; x++)
        if (row[x] != 0)
          bm = (CreaseBox) { MIN (bm.x0, x), MIN (bm.y0, y), MAX (bm.x1, x), MAX (bm.y1, y) };
    }
  return bm;
}

static CreaseBox
grown (const Folds *f, const CreaseBox *b, int m)
{
  return (CreaseBox) { MAX (0, b->x0 - m), MAX (0, b->y0 - m), MIN (f->w - 1, b->x1 + m),
                       MIN (f->h - 1, b->y1 + m) };
}

static CreaseBox
joined (const CreaseBox *a, const CreaseBox *b)
{
  return (CreaseBox) { MIN (a->x0, b->x0), MIN (a->y0, b->y0), MAX (a->x1, b->x1),
                       MAX (a->y1, b->y1) };
}

/* Where each blur's output is read when only BM and its neighbours are (box B of BM):
 * the gate's energies on B + 1; the tensor, which the direction reads on the needed
 * pixels, on their box; the gradients' blur one pixel and the tensor's reach beyond; L,
 * which the band is made of, wherever that is read (the gradients' blur and the
 * smoothing along, from the needed pixels, and the energies). The kernels reach
 * ceil (4 σ) (at most), the smoothing along ceil (3 σ_a) and one more for its bilinear
 * samples. Each blur's pixels outside its box are left as they were and read by no
 * pixel inside the boxes after it. */
static void
blur_parts (Folds *f, CreaseBox bm)
{
  CreaseBox along_on;
  int rho = (int) ceil (4.0 * f->rho), need = 2 + (int) ceil (4.0 * MIN (f->rho, 1000.0));

  f->parts = !crease_box_empty (&bm) && f->rho < 1000.0 && f->sigma_g < 1000.0
             && f->sigma_a < 1000.0;
  if (!f->parts)
    return;
  f->gate = grown (f, &bm, 1);
  f->energies = grown (f, &f->gate, rho);
  f->tensor = grown (f, &bm, need);
  f->products = grown (f, &f->tensor, rho);
  f->gradient = grown (f, &f->products, 1);
  along_on = grown (f, &f->tensor, (int) ceil (3.0 * f->sigma_a) + 1);
  f->smooth_on = grown (f, &f->gradient, (int) ceil (4.0 * f->sigma_g));
  f->smooth_on = joined (&f->smooth_on, &along_on);
  f->smooth_on = joined (&f->smooth_on, &f->energies);
}

void
crease_folds_filter_box (const float *d, int width, int height, const CreaseRect *area,
                         double iod, const CreaseFoldsParams *params, float *out)
{
  CreaseFoldsScratch scratch = { 0 };

  crease_folds_filter_box_kept (d, width, height, area, iod, params, NULL, &scratch, out);
  crease_folds_scratch_clear (&scratch);
}

void
crease_folds_filter_box_kept (const float *d, int width, int height,
                              const CreaseRect *area, double iod,
                              const CreaseFoldsParams *params, const CreaseLabels *read,
                              CreaseFoldsScratch *scratch, float *out)
{
  g_return_if_fail (d != NULL && out != NULL && scratch != NULL);
  memcpy (out, d, (gsize) width * height * sizeof (float));
  if (area != NULL)
    crease_folds_filter_box_into (d, width, height, area, iod, params, read, scratch, out);
}

void
crease_folds_filter_box_into (const float *d, int width, int height,
                              const CreaseRect *area, double iod,
                              const CreaseFoldsParams *params, const CreaseLabels *read,
                              CreaseFoldsScratch *scratch, float *out)
{
  int x0, y0, r;
  gsize n;
  Folds f;
  float **all[] = { &f.box, &f.smooth, &f.band, &f.ax, &f.ay, &f.t[0], &f.t[1], &f.t[2], &f.t[3] };

  g_return_if_fail (d != NULL && out != NULL && scratch != NULL && area != NULL);
  g_return_if_fail (area->x >= 0 && area->y >= 0 && area->x + area->width <= width
                    && area->y + area->height <= height);
  x0 = area->x;
  y0 = area->y;
  f = (Folds) { area->width, area->height, params->smooth_iod * iod,
                params->gradient_iod * iod, params->tensor_iod * iod,
                params->along_iod * iod, params };
  n = (gsize) f.w * f.h;
  /* One block for the nine planes, on huge pages. Every step writes its planes before it
   * reads them (for BM alone, on the boxes of blur_parts(): outside them a plane may hold
   * what a filtering before left, which no pixel read depends on), so what a kept block
   * holds from before never shows. */
  if (scratch->len < G_N_ELEMENTS (all) * n)
    {
      crease_folds_scratch_clear (scratch);
      scratch->planes = (float *) crease_try_alloc_bytes (G_N_ELEMENTS (all) * n * sizeof (float));
      g_return_if_fail (scratch->planes != NULL);
      scratch->len = G_N_ELEMENTS (all) * n;
    }
  for (guint k = 0; k < G_N_ELEMENTS (all); k++)
    *all[k] = scratch->planes + k * n;
  if (read != NULL)
    {
      /* A pixel read is L + w · S there, w from the energies blurred by ρ (a kernel of
       * radius ceil (4 ρ)): S, and the direction it is smoothed along, are needed that
       * far around each pixel read, and the pixels read are the painted ones and their
       * neighbours. One more pixel to spare. */
      g_return_if_fail (read->width == width && read->height == height);
      r = 2 + (int) ceil (4.0 * MIN (f.rho, 1000.0));
      if (scratch->need_len < n)
        {
          g_free (scratch->need);
          scratch->need = g_malloc (n);
          scratch->need_len = n;
          g_clear_pointer (&scratch->need_of, g_free);
        }
      if (!need_kept (scratch, read, area, r))
        {
          needed_pixels (read, area, r, scratch->need);
          scratch->painted = painted_box (read, area);
        }
      f.need = scratch->need;
      blur_parts (&f, scratch->painted);
    }
  for (int y = 0; y < f.h; y++)
    memcpy (f.box + (gsize) y * f.w, d + (gsize) (y0 + y) * width + x0, f.w * sizeof (float));
  blur (&f, f.box, f.smooth, f.sigma_l, &f.smooth_on);
  per_pixel (&f, band_job);
  orientation (&f);
  along (f.band, f.ax, f.ay, f.need, f.w, f.h, f.sigma_a, f.t[3]);
  keep_gate (&f);
  for (int y = 0; y < f.h; y++)
    memcpy (out + (gsize) (y0 + y) * width + x0, f.box + (gsize) y * f.w, f.w * sizeof (float));
}
