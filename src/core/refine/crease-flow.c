/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Dense alignment of the source pair: a smooth Horn–Schunck flow on the skin's fine texture. */
#include "config.h"

#include <math.h>
#include <string.h>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "crease-eri.h"
#include "crease-flow.h"
#include "crease-parallel.h"
#include "crease-plane.h"

/* Two levels: the mesh has already aligned the pair to a few pixels, and a coarser level
 * sees only wrinkle-scale structure, which the flow must not follow (doc/algorithm.md §10). */
#define LEVELS 2
#define MIN_SIDE 24
#define WARPS 2
/* Red-black successive over-relaxation: ten sweeps at ω = 1.6 come closer to the
 * solution than twenty of plain Gauss–Seidel (on the synthetic pair of tests/test-flow.c
 * the same texture left, on the real pairs a few points more of it cancelled). */
#define ITERATIONS 10
#define OMEGA 1.6f
#define FADE_PX 16.0
/* The flow is found on Y - G(σ) (in pixels of the te grid): pores, stubble, fine
 * hair. A wrinkle (σ 2-4 px) has little energy there, so it pulls the flow little. */
#define TEXTURE_SIGMA 1.0

typedef struct {
  int w, h;
  float *fixed, *moving;
} Level;

/* Catmull-Rom weights of the samples at -1, 0, 1, 2 for an offset @t in [0, 1). */
static void
cubic_weights (float t, float *w)
{
  float t2 = t * t, t3 = t2 * t;

  w[0] = 0.5f * (-t3 + 2 * t2 - t);
  w[1] = 0.5f * (3 * t3 - 5 * t2 + 2);
  w[2] = 0.5f * (-3 * t3 + 4 * t2 + t);
  w[3] = 0.5f * (t3 - t2);
}

static float
sample_cubic (const float *p, int w, int h, float x, float y)
{
  int ix, iy;
  float wx[4], wy[4], s = 0;

  x = CLAMP (x, 0.0f, (float) (w - 1));
  y = CLAMP (y, 0.0f, (float) (h - 1));
  ix = (int) x;
  iy = (int) y;
  cubic_weights (x - ix, wx);
  cubic_weights (y - iy, wy);
  if (ix >= 1 && iy >= 1 && ix + 2 < w && iy + 2 < h)
    {
      /* the same sums without the clamps, which change nothing here */
      const float *row = p + (gsize) (iy - 1) * w + ix - 1;

      for (int j = 0; j < 4; j++, row += w)
        s += wy[j] * (((wx[0] * row[0] + wx[1] * row[1]) + wx[2] * row[2]) + wx[3] * row[3]);
      return s;
    }
  for (int j = 0; j < 4; j++)
    {
      const float *row = p + (gsize) CLAMP (iy - 1 + j, 0, h - 1) * w;
      float r = 0;

      for (int i = 0; i < 4; i++)
        r += wx[i] * row[CLAMP (ix - 1 + i, 0, w - 1)];
      s += wy[j] * r;
    }
  return s;
}

typedef struct {
  const float *in;
  float *rows, *out;
  int w, h, nw, nh;
} Halve;

static const float HALVE_KERNEL[5] = { 1 / 16.f, 4 / 16.f, 6 / 16.f, 4 / 16.f, 1 / 16.f };

static void
halve_rows_job (guint index, guint n, gpointer data)
{
  const Halve *d = data;
  int w = d->w, nw = d->nw, y0 = (int) ((gint64) d->h * index / n);
  int y1 = (int) ((gint64) d->h * (index + 1) / n);

  for (int y = y0; y < y1; y++)
    for (int x = 0; x < nw; x++)
      {
        float s = 0;
        for (int k = -2; k <= 2; k++)
          s += HALVE_KERNEL[k + 2] * d->in[y * w + CLAMP (2 * x + k, 0, w - 1)];
        d->rows[y * nw + x] = s;
      }
}

static void
halve_columns_job (guint index, guint n, gpointer data)
{
  const Halve *d = data;
  int h = d->h, nw = d->nw, y0 = (int) ((gint64) d->nh * index / n);
  int y1 = (int) ((gint64) d->nh * (index + 1) / n);

  for (int y = y0; y < y1; y++)
    for (int x = 0; x < nw; x++)
      {
        float s = 0;
        for (int k = -2; k <= 2; k++)
          s += HALVE_KERNEL[k + 2] * d->rows[CLAMP (2 * y + k, 0, h - 1) * nw + x];
        d->out[y * nw + x] = s;
      }
}

/* [1 4 6 4 1] / 16 blur, then every second pixel; rows in parallel, each value
 * computed alone. */
static float *
downsample (const float *in, int w, int h, int *ow, int *oh)
{
  int nw = (w + 1) / 2, nh = (h + 1) / 2;
  g_autofree float *rows = g_new (float, (gsize) nw * h);
  float *out = g_new (float, (gsize) nw * nh);
  Halve d = { in, rows, out, w, h, nw, nh };
  guint chunks = MAX (1, MIN ((guint) nh, crease_parallel_chunks ((gsize) w * h)));

  crease_parallel_for (chunks, halve_rows_job, &d);
  crease_parallel_for (chunks, halve_columns_job, &d);
  *ow = nw;
  *oh = nh;
  return out;
}

typedef struct {
  const Level *lv;
  float *u, *v;
  /* it holds it - ix u0 - iy v0 about the warp's flow (u0, v0), inv 1 / (a2 + ix² + iy²) */
  const float *ix, *iy, *it, *inv, *mw;
  float a2, cap, omega;
  int colour;
} Sweep;

static void
rows_of (guint index, guint n, int h, int *r0, int *r1)
{
  *r0 = (int) ((gint64) h * index / n);
  *r1 = (int) ((gint64) h * (index + 1) / n);
}

/* The data terms of the current warp: derivatives of the mean of both images (warped
 * moving), and the difference. */
static void
derivatives_job (guint index, guint n, gpointer data)
{
  const Sweep *s = data;
  const Level *lv = s->lv;
  int w = lv->w, h = lv->h, r0, r1;
  float *ix = (float *) s->ix, *iy = (float *) s->iy, *it = (float *) s->it;
  const float *mw = s->mw;

  rows_of (index, n, h, &r0, &r1);
  for (int y = r0; y < r1; y++)
    for (int x = 0; x < w; x++)
      {
        int i = y * w + x, xl = MAX (x - 1, 0), xr = MIN (x + 1, w - 1);
        int yu = MAX (y - 1, 0), yd = MIN (y + 1, h - 1);
        float dxm = (mw[y * w + xr] - mw[y * w + xl]) / MAX (xr - xl, 1);
        float dxf = (lv->fixed[y * w + xr] - lv->fixed[y * w + xl]) / MAX (xr - xl, 1);
        float dym = (mw[yd * w + x] - mw[yu * w + x]) / MAX (yd - yu, 1);
        float dyf = (lv->fixed[yd * w + x] - lv->fixed[yu * w + x]) / MAX (yd - yu, 1);
        ix[i] = 0.5f * (dxm + dxf);
        iy[i] = 0.5f * (dym + dyf);
        it[i] = mw[i] - lv->fixed[i];
      }
}

static void
warp_job (guint index, guint n, gpointer data)
{
  const Sweep *s = data;
  const Level *lv = s->lv;
  int w = lv->w, h = lv->h, r0, r1;
  float *mw = (float *) s->mw;

  rows_of (index, n, h, &r0, &r1);
  for (int y = r0; y < r1; y++)
    for (int x = 0; x < w; x++)
      mw[y * w + x] = crease_plane_bilinearf (lv->moving, w, h, x + s->u[y * w + x],
                                              y + s->v[y * w + x]);
}

/* One pixel of a sweep: the over-relaxed Horn–Schunck update of (u, v) at @i from its
 * neighbours @l, @r, @up, @dn (the pixel itself beyond the border). */
static inline void
sweep_pixel (const Sweep *s, int i, int l, int r, int up, int dn)
{
  float *u = s->u, *v = s->v;
  float ub = 0.25f * (u[l] + u[r] + u[up] + u[dn]);
  float vb = 0.25f * (v[l] + v[r] + v[up] + v[dn]);
  float t = (s->ix[i] * ub + s->iy[i] * vb + s->it[i]) * s->inv[i];

  u[i] = CLAMP (u[i] + s->omega * (ub - s->ix[i] * t - u[i]), -s->cap, s->cap);
  v[i] = CLAMP (v[i] + s->omega * (vb - s->iy[i] * t - v[i]), -s->cap, s->cap);
}

#ifdef __SSE2__
/* p[0], p[2], p[4], p[6]: four pixels of one colour. */
static inline __m128
every_second (const float *p)
{
  return _mm_shuffle_ps (_mm_loadu_ps (p), _mm_loadu_ps (p + 4), 0x88);
}

/* CLAMP (x, lo, hi) lane by lane, NaN included. */
static inline __m128
clamp4 (__m128 x, __m128 lo, __m128 hi)
{
  __m128 above = _mm_cmpgt_ps (x, hi), below = _mm_cmplt_ps (x, lo);
  __m128 low = _mm_or_ps (_mm_and_ps (below, lo), _mm_andnot_ps (below, x));

  return _mm_or_ps (_mm_and_ps (above, hi), _mm_andnot_ps (above, low));
}

static inline void
store_every_second (float *p, __m128 x)
{
  float lanes[4];

  _mm_storeu_ps (lanes, x);
  p[0] = lanes[0];
  p[2] = lanes[1];
  p[4] = lanes[2];
  p[6] = lanes[3];
}

/* sweep_pixel() at @i, @i + 2, @i + 4 and @i + 6, away from the borders: the same
 * operations in the same order on each lane. The loads also read pixels of this colour
 * in the rows above and below, unused: those rows must be this thread's. */
static void
sweep_four (const Sweep *s, int i, int w)
{
  float *u = s->u, *v = s->v;
  __m128 quarter = _mm_set1_ps (0.25f), omega = _mm_set1_ps (s->omega);
  __m128 hi = _mm_set1_ps (s->cap), lo = _mm_set1_ps (-s->cap);
  __m128 ub = _mm_mul_ps (quarter, _mm_add_ps (_mm_add_ps (_mm_add_ps (every_second (u + i - 1),
                                                                       every_second (u + i + 1)),
                                                           every_second (u + i - w)),
                                               every_second (u + i + w)));
  __m128 vb = _mm_mul_ps (quarter, _mm_add_ps (_mm_add_ps (_mm_add_ps (every_second (v + i - 1),
                                                                       every_second (v + i + 1)),
                                                           every_second (v + i - w)),
                                               every_second (v + i + w)));
  __m128 ix = every_second (s->ix + i), iy = every_second (s->iy + i);
  __m128 t = _mm_mul_ps (_mm_add_ps (_mm_add_ps (_mm_mul_ps (ix, ub), _mm_mul_ps (iy, vb)),
                                     every_second (s->it + i)),
                         every_second (s->inv + i));
  __m128 u0 = every_second (u + i), v0 = every_second (v + i);

  store_every_second (u + i, clamp4 (_mm_add_ps (u0, _mm_mul_ps (omega, _mm_sub_ps (_mm_sub_ps (ub, _mm_mul_ps (ix, t)), u0))), lo, hi));
  store_every_second (v + i, clamp4 (_mm_add_ps (v0, _mm_mul_ps (omega, _mm_sub_ps (_mm_sub_ps (vb, _mm_mul_ps (iy, t)), v0))), lo, hi));
}
#endif

/* Half a red-black over-relaxed Gauss–Seidel sweep: the pixels of one colour, each of which
 * neighbours of the other, so rows run in parallel and the result does not depend on
 * the number of threads. */
static void
sweep_job (guint index, guint n, gpointer data)
{
  const Sweep *s = data;
  int w = s->lv->w, h = s->lv->h, r0, r1;

  rows_of (index, n, h, &r0, &r1);
  for (int y = r0; y < r1; y++)
    {
      int x = (y + s->colour) & 1, row = y * w;

#ifdef __SSE2__
      /* Rows inside the band, whose neighbours' rows no other thread writes. */
      if (y > r0 && y < r1 - 1)
        {
          if (x == 0)
            {
              sweep_pixel (s, row, row, row + 1, row - w, row + w);
              x = 2;
            }
          for (; x + 8 < w; x += 8)
            sweep_four (s, row + x, w);
        }
#endif
      for (; x < w; x += 2)
        {
          int i = row + x, l = x > 0 ? i - 1 : i, r = x < w - 1 ? i + 1 : i;
          int up = y > 0 ? i - w : i, dn = y < h - 1 ? i + w : i;

          sweep_pixel (s, i, l, r, up, dn);
        }
    }
}

/* Folds the flow the warp was linearised about into the data terms, so that a sweep
 * costs one multiplication where it cost a division. */
static void
fold_job (guint index, guint n, gpointer data)
{
  const Sweep *s = data;
  int w = s->lv->w, r0, r1;
  float *it = (float *) s->it, *inv = (float *) s->inv;

  rows_of (index, n, s->lv->h, &r0, &r1);
  for (gsize i = (gsize) r0 * w; i < (gsize) r1 * w; i++)
    {
      it[i] -= s->ix[i] * s->u[i] + s->iy[i] * s->v[i];
      inv[i] = 1.0f / (s->a2 + s->ix[i] * s->ix[i] + s->iy[i] * s->iy[i]);
    }
}

/* One pyramid level: a few warps, each followed by red-black over-relaxed sweeps of
 * Horn–Schunck linearised about the current flow. */
static void
solve_level (const Level *lv, float *u, float *v, double alpha, float cap)
{
  gsize n = (gsize) lv->w * lv->h;
  g_autofree float *ix = g_new (float, n), *iy = g_new (float, n), *it = g_new (float, n);
  g_autofree float *inv = g_new (float, n), *mw = g_new (float, n);
  Sweep s = { lv, u, v, ix, iy, it, inv, mw, (float) (alpha * alpha), cap, OMEGA, 0 };
  /* at least 2 rows a piece, and a piece per thread on a large grid */
  guint chunks = MAX (1, MIN ((guint) lv->h / 2, crease_parallel_chunks (4 * n)));

  for (int warp = 0; warp < WARPS; warp++)
    {
      crease_parallel_for (chunks, warp_job, &s);
      crease_parallel_for (chunks, derivatives_job, &s);
      crease_parallel_for (chunks, fold_job, &s);
      for (int iter = 0; iter < ITERATIONS; iter++)
        for (s.colour = 0; s.colour < 2; s.colour++)
          crease_parallel_for (chunks, sweep_job, &s);
    }
}

typedef struct {
  const float *u;
  float *fu;
  int w, h, fw, fh;
} Upsample;

static void
upsample_job (guint index, guint n, gpointer data)
{
  const Upsample *j = data;
  int r0, r1;

  rows_of (index, n, j->fh, &r0, &r1);
  for (int y = r0; y < r1; y++)
    for (int x = 0; x < j->fw; x++)
      j->fu[y * j->fw + x] = 2.0f * crease_plane_bilinearf (j->u, j->w, j->h, (x + 0.5f) / 2 - 0.5f,
                                                            (y + 0.5f) / 2 - 0.5f);
}

/* The flow of a (w x h) level interpolated onto the next finer (fw x fh) level. */
static void
upsample_flow (const float *u, int w, int h, float *fu, int fw, int fh)
{
  Upsample j = { u, fu, w, h, fw, fh };

  crease_parallel_for (MAX (1, MIN ((guint) fh, crease_parallel_chunks ((gsize) fw * fh))),
                       upsample_job, &j);
}

static void
crop (const float *plane, int width, int x0, int y0, int w, int h, float *out)
{
  for (int y = 0; y < h; y++)
    memcpy (out + (gsize) y * w, plane + (gsize) (y0 + y) * width + x0, w * sizeof (float));
}

/* The flow follows the skin's fine texture, not its shading: it is found on a high-pass
 * of Y (Y - G(σ)), where a wrinkle, a change of shading wider than the band, weighs
 * little, so that aligning cannot flow it away. Measured on a synthetic pair (a neutral
 * displaced by a known field plus painted folds, tests/test-flow.c): the band 0.7-3 px
 * used before kept 48 % of the folds' energy, this one 90 %. */
static void
texture_band (float *p, int w, int h)
{
  gsize n = (gsize) w * h;
  g_autofree float *lo = g_new (float, n);

  crease_gaussian_blur (p, lo, w, h, TEXTURE_SIGMA);
  for (gsize i = 0; i < n; i++)
    p[i] = 4.0f * (p[i] - lo[i]);   /* the gain keeps alpha on the scale of Y */
}

typedef struct {
  const float *moving;
  float *out;
  const float *u, *v;
  int width, height, x0, y0, w, h;
} Resample;

static void
resample_job (guint index, guint n, gpointer data)
{
  const Resample *r = data;
  int w = r->w, h = r->h, r0, r1;

  rows_of (index, n, h, &r0, &r1);
  for (int y = r0; y < r1; y++)
    for (int x = 0; x < w; x++)
      {
        double edge = MIN (MIN (x, w - 1 - x), MIN (y, h - 1 - y));
        float fade = (float) MIN (1.0, edge / FADE_PX);
        int i = y * w + x;

        r->out[(gsize) (r->y0 + y) * r->width + r->x0 + x]
            = sample_cubic (r->moving, r->width, r->height, r->x0 + x + fade * r->u[i],
                            r->y0 + y + fade * r->v[i]);
      }
}

void
crease_flow_align (const float *fixed, const float *moving, float *out, int width,
                   int height, int x0, int y0, int x1, int y1, double alpha, double max_px)
{
  g_return_if_fail (fixed && moving && out && out != moving);
  memcpy (out, moving, (gsize) width * height * sizeof (float));
  crease_flow_align_box (fixed, moving, out, width, height, x0, y0, x1, y1, alpha, max_px);
}

void
crease_flow_align_box (const float *fixed, const float *moving, float *out, int width,
                       int height, int x0, int y0, int x1, int y1, double alpha, double max_px)
{
  Level levels[LEVELS];
  int n_levels = 1, w, h;
  g_autofree float *u = NULL, *v = NULL;

  g_return_if_fail (fixed && moving && out && out != moving);
  x0 = CLAMP (x0, 0, width);
  x1 = CLAMP (x1, x0, width);
  y0 = CLAMP (y0, 0, height);
  y1 = CLAMP (y1, y0, height);
  w = x1 - x0;
  h = y1 - y0;
  if (w < MIN_SIDE || h < MIN_SIDE)
    return;

  levels[0] = (Level) { w, h, g_new (float, (gsize) w * h), g_new (float, (gsize) w * h) };
  crop (fixed, width, x0, y0, w, h, levels[0].fixed);
  crop (moving, width, x0, y0, w, h, levels[0].moving);
  texture_band (levels[0].fixed, w, h);
  texture_band (levels[0].moving, w, h);
  while (n_levels < LEVELS && MIN (levels[n_levels - 1].w, levels[n_levels - 1].h) >= 2 * MIN_SIDE)
    {
      Level *lo = &levels[n_levels - 1], *hi = &levels[n_levels];
      hi->fixed = downsample (lo->fixed, lo->w, lo->h, &hi->w, &hi->h);
      hi->moving = downsample (lo->moving, lo->w, lo->h, &hi->w, &hi->h);
      n_levels++;
    }

  u = g_new0 (float, (gsize) levels[n_levels - 1].w * levels[n_levels - 1].h);
  v = g_new0 (float, (gsize) levels[n_levels - 1].w * levels[n_levels - 1].h);
  for (int l = n_levels - 1; l >= 0; l--)
    {
      const Level *lv = &levels[l];

      solve_level (lv, u, v, alpha, (float) ldexp (max_px, -l));
      if (l > 0)
        {
          const Level *fine = &levels[l - 1];
          float *fu = g_new (float, (gsize) fine->w * fine->h);
          float *fv = g_new (float, (gsize) fine->w * fine->h);
          upsample_flow (u, lv->w, lv->h, fu, fine->w, fine->h);
          upsample_flow (v, lv->w, lv->h, fv, fine->w, fine->h);
          g_free (u);
          g_free (v);
          u = fu;
          v = fv;
        }
    }

  /* Catmull-Rom, not bilinear: a bilinear resampling would blur F_sn's texture (by a
   * third of its energy at the finest scale), which would lower the fine energy of
   * D_src without aligning anything. */
  {
    Resample r = { moving, out, u, v, width, height, x0, y0, w, h };

    crease_parallel_for (MAX (1, MIN ((guint) h, crease_parallel_chunks ((gsize) w * h))),
                         resample_job, &r);
  }
  for (int l = 0; l < n_levels; l++)
    {
      g_free (levels[l].fixed);
      g_free (levels[l].moving);
    }
}
