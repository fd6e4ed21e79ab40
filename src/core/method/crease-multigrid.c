/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Geometric multigrid-preconditioned CG for the DaWF normal matrix on a pixel mask. */
#include "config.h"

#include "crease-multigrid.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <suitesparse/cholmod.h>

/* Grids at or below this many unknowns are solved directly. At 2000 the coarsest factor
 * was most of a cold build of a few-thousand-pixel region (6361 unknowns: 7.4 ms CPU
 * against 1.5 at 250), for the same iterations. */
#define COARSEST_MAX 250
#define MAX_LEVELS 16
/* Gauss-Seidel sweeps before and after the coarse correction. */
#define SMOOTH_STEPS 1

/* One grid: a box of cells with a margin of inactive cells all round, so that the nine
 * neighbours of an active cell are always inside. Stencil k = (dy + 1) * 3 + dx + 1,
 * k = 4 the diagonal; coefficients towards inactive cells are 0 and vectors are kept 0
 * on inactive cells, so loops need no bounds checks. */
typedef struct {
  int w, h;
  int ox, oy;             /* grid coordinates of cell 0: even, cell (i, j) is (ox+i, oy+j) */
  int iw, ih;             /* the image at this level: coordinates 0..iw-1, 0..ih-1 */
  gsize cells;
  int n_active;
  int off[9];
  guint8 *active;
  int *runs;              /* [start, end) cell ranges of active cells, in order */
  int n_runs;
  float *coef;            /* 9 per cell; freed on level 0 once the coarse grids are
                           * built, as its sweeps need only the diagonal */
  float *pw;              /* coarse levels: 9 interpolation weights per cell, to the
                           * fine cells at offsets (k % 3 - 1, k / 3 - 1) from its own */
  double *diag, *inv_diag;   /* contiguous copies of the diagonal and its inverse */
  double *x, *b, *r;
} Level;

struct _CreaseMultigrid {
  int n;
  int *cell;              /* level-0 cell of each unknown */
  Level levels[MAX_LEVELS];
  int n_levels;
  double *sol, *res, *dir, *prod;   /* CG vectors on level-0 cells; res is level 0 b */
  /* The coarsest grid, factorised. */
  cholmod_common common;
  cholmod_factor *factor;
  cholmod_dense *cb, *cx, *cy, *ce;
  int *coarse_cells;
};

/* Loops over the active cells only: thin diagonal strokes fill a few % of their box. */
#define FOR_ACTIVE(l, c) \
  for (int r_ = 0; r_ < (l)->n_runs; r_++) \
    for (gsize c = (l)->runs[2 * r_]; c < (gsize) (l)->runs[2 * r_ + 1]; c++)

static void
level_find_runs (Level *l)
{
  int n = 0;

  /* Cell 0 and the last cell are margin, never active. */
  for (gsize c = 1; c < l->cells; c++)
    n += l->active[c] && !l->active[c - 1];
  l->runs = g_new (int, 2 * n + 2);
  l->n_runs = 0;
  for (gsize c = 1; c < l->cells; c++)
    {
      if (l->active[c] && !l->active[c - 1])
        l->runs[2 * l->n_runs] = (int) c;
      else if (!l->active[c] && l->active[c - 1])
        l->runs[2 * l->n_runs++ + 1] = (int) c;
    }
}

/* Bilinear interpolation weight of fine coordinate 2 X + d (d = -1, 0, 1) from coarse X,
 * on an axis where the image has @extent fine cells. Past the last image cell the error
 * is not 0 but continues (no equations there), so an odd last cell takes its one
 * coarse neighbour whole; without that a region on the bottom border took 56 CG
 * iterations instead of 7. */
static double
axis_weight (int X, int d, int extent)
{
  if (d == 0)
    return 1.0;
  return d == 1 && 2 * X + 1 == extent - 1 ? 1.0 : 0.5;
}

static int
floor_even (int v)
{
  return v & ~1;
}

static void
level_init (Level *l, int ox, int oy, int w, int h)
{
  l->ox = ox;
  l->oy = oy;
  l->w = w;
  l->h = h;
  l->cells = (gsize) w * h;
  l->n_active = 0;
  for (int k = 0; k < 9; k++)
    l->off[k] = (k / 3 - 1) * w + (k % 3 - 1);
  l->active = g_new0 (guint8, l->cells);
  l->coef = g_new0 (float, l->cells * 9);
  /* read on active cells only */
  l->diag = g_new (double, l->cells);
  l->inv_diag = g_new (double, l->cells);
  l->x = g_new0 (double, l->cells);
  l->b = g_new0 (double, l->cells);
  l->r = g_new0 (double, l->cells);
}

static void
level_clear (Level *l)
{
  g_free (l->active);
  g_free (l->runs);
  g_free (l->coef);
  g_free (l->pw);
  g_free (l->diag);
  g_free (l->inv_diag);
  g_free (l->x);
  g_free (l->b);
  g_free (l->r);
}

/* doc/algorithm.md §5 normal matrix on level 0, from the image mask. */
static void
build_fine (CreaseMultigrid *mg, const guint8 *bm, int width, int height, const int *pixels)
{
  int x0 = G_MAXINT, x1 = -1, y0 = G_MAXINT, y1 = -1;
  Level *l = &mg->levels[0];

  for (int j = 0; j < mg->n; j++)
    {
      int x = pixels[j] % width, y = pixels[j] / width;

      x0 = MIN (x0, x);
      x1 = MAX (x1, x);
      y0 = MIN (y0, y);
      y1 = MAX (y1, y);
    }
  level_init (l, floor_even (x0 - 1), floor_even (y0 - 1), x1 + 2 - floor_even (x0 - 1),
              y1 + 2 - floor_even (y0 - 1));
  l->iw = width;
  l->ih = height;
  mg->cell = g_new (int, mg->n);
  for (int j = 0; j < mg->n; j++)
    {
      int x = pixels[j] % width, y = pixels[j] / width;
      int c = (y - l->oy) * l->w + (x - l->ox);
      float *a = l->coef + (gsize) c * 9;
      int diag = 0;

      mg->cell[j] = c;
      l->active[c] = 1;
      if (x > 0 && x < width - 1 && y > 0 && y < height - 1)
        {
          static const float coefficient[2] = { 0.0f, -2.0f };
          const guint8 *q = bm + (gsize) y * width + x;

          for (int k = 0; k < 9; k++)
            {
              int v = k != 4 && q[(k / 3 - 1) * width + k % 3 - 1] != 0;

              a[k] = coefficient[v];
              diag += k != 4 ? 1 + v : 0;
            }
          a[4] = (float) diag;
          continue;
        }
      for (int k = 0; k < 9; k++)
        {
          int px = x + k % 3 - 1, py = y + k / 3 - 1;

          if (k == 4 || px < 0 || px >= width || py < 0 || py >= height)
            continue;
          if (bm[py * width + px])
            {
              a[k] = -2.0f;
              diag += 2;
            }
          else
            diag += 1;
        }
      a[4] = (float) diag;
    }
  l->n_active = mg->n;
}

/* The fine cell of coarse cell @c. */
static gsize
fine_of (const Level *f, const Level *c, gsize cell)
{
  int i = (int) (cell % c->w), j = (int) (cell / c->w);

  return (gsize) (2 * (c->oy + j) - f->oy) * f->w + (2 * (c->ox + i) - f->ox);
}

/* For coarse neighbour d = (dx + 1) + 3 (dy + 1) of a coarse cell, the fine cells its
 * weights reach among the 5 × 5 around the cell, fine offset (ex, ey): u index
 * (ey + 2) * 5 + ex + 2, and d's weight there, e = (ey - 2 dy + 1) * 3 + ex - 2 dx + 1;
 * entries REACH_FIRST[d] .. REACH_FIRST[d + 1] - 1. */
static const guint8 REACH_FIRST[10] = { 0, 4, 10, 14, 20, 29, 35, 39, 45, 49 };
static const guint8 REACH_U[49] = { 0, 1, 5, 6, 1, 2, 3, 6, 7, 8, 3, 4, 8, 9, 5, 6, 10, 11, 15, 16, 6, 7, 8, 11, 12, 13, 16, 17, 18, 8, 9, 13, 14, 18, 19, 15, 16, 20, 21, 16, 17, 18, 21, 22, 23, 18, 19, 23, 24 };
static const guint8 REACH_E[49] = { 4, 5, 7, 8, 3, 4, 5, 6, 7, 8, 3, 4, 6, 7, 1, 2, 4, 5, 7, 8, 0, 1, 2, 3, 4, 5, 6, 7, 8, 0, 1, 3, 4, 6, 7, 1, 2, 4, 5, 0, 1, 2, 3, 4, 5, 0, 1, 3, 4 };

/* Row @ci of Pᵀ M P: first u = Pᵀ M on the 5 × 5 fine cells around the coarse cell's
 * own (fine offsets -2..2), then its products with the interpolation weights of the 3 × 3
 * coarse neighbours that reach them. Coefficients and weights are 0 towards inactive
 * cells, so nothing is tested. Every product and sum is exact in double (dyadic values of
 * a few dozen bits), so the order of the sums does not change the result. */
static void
galerkin_stencil (const Level *f, const Level *c, gsize ci, float *out)
{
  const float *pw = c->pw + ci * 9;
  gsize f0 = fine_of (f, c, ci);
  double u[25] = { 0 };

  for (int k0 = 0; k0 < 9; k0++)
    {
      gsize fc = f0 + f->off[k0];
      const float *a = f->coef + fc * 9;
      double wi = pw[k0];
      double *row = u + (k0 / 3) * 5 + k0 % 3;

      if (wi == 0.0 || !f->active[fc])
        continue;
      for (int r = 0; r < 3; r++, row += 5, a += 3)
        {
          row[0] += wi * a[0];
          row[1] += wi * a[1];
          row[2] += wi * a[2];
        }
    }
  for (int d = 0; d < 9; d++)
    {
      const float *pj = c->pw + (ci + c->off[d]) * 9;
      double acc = 0.0;

      for (int t = REACH_FIRST[d]; t < REACH_FIRST[d + 1]; t++)
        acc += u[REACH_U[t]] * pj[REACH_E[t]];
      out[d] = (float) acc;
    }
}

/* Whether nothing coarse cell (@x, @y) reads, directly or through the symmetric mean
 * with a neighbour, lies in @dirty (fine coordinates): its stencil reads fine cells
 * within 2 of its own, and a neighbour's within 2 of that. */
static gboolean
clean_cell (int x, int y, const CreaseBox *dirty)
{
  return crease_box_empty (dirty) || 2 * x + 4 < dirty->x0 || 2 * x - 4 > dirty->x1
         || 2 * y + 4 < dirty->y0 || 2 * y - 4 > dirty->y1;
}

/* The stencil of @old's cell at coarse coordinates (@x, @y), when @old has it active. */
static const float *
old_stencil (const Level *old, int x, int y)
{
  int i = x - old->ox, j = y - old->oy;

  if (old->coef == NULL || i < 0 || j < 0 || i >= old->w || j >= old->h
      || !old->active[(gsize) j * old->w + i])
    return NULL;
  return old->coef + ((gsize) j * old->w + i) * 9;
}

/* Coarse grid: the fine points of even coordinates; Galerkin stencils Pᵀ M P with
 * bilinear P (coarse points outside the mask dropped, as the error is 0 there). With
 * @old (nullable), the same level of a hierarchy whose finer levels differ from these
 * only inside @dirty, a stencil that reads nothing there is @old's: the same arithmetic
 * on the same values. */
static void
build_coarse (const Level *f, Level *c, const Level *old, const CreaseBox *dirty)
{
  int fx1 = f->ox + f->w - 1, fy1 = f->oy + f->h - 1;
  int ox = floor_even (f->ox / 2 - 1), oy = floor_even (f->oy / 2 - 1);
  g_autofree guint8 *made = NULL;

  level_init (c, ox, oy, fx1 / 2 + 2 - ox, fy1 / 2 + 2 - oy);
  c->iw = (f->iw + 1) / 2;
  c->ih = (f->ih + 1) / 2;
  c->pw = g_new0 (float, c->cells * 9);
  for (int j = 1; j < c->h - 1; j++)
    for (int i = 1; i < c->w - 1; i++)
      {
        int fi = 2 * (ox + i) - f->ox, fj = 2 * (oy + j) - f->oy;
        gsize ci = (gsize) j * c->w + i;

        if (fi > 0 && fi < f->w - 1 && fj > 0 && fj < f->h - 1
            && f->active[(gsize) fj * f->w + fi])
          {
            c->active[ci] = 1;
            c->n_active++;
            /* 0 towards inactive fine cells, whose x and r stay 0 */
            for (int d = 0; d < 9; d++)
              c->pw[ci * 9 + d] = f->active[(gsize) fj * f->w + fi + f->off[d]]
                                  ? (float) (axis_weight (ox + i, d % 3 - 1, f->iw)
                                             * axis_weight (oy + j, d / 3 - 1, f->ih))
                                  : 0.0f;
          }
      }
  made = g_new0 (guint8, c->cells);
  for (gsize ci = 0; ci < c->cells; ci++)
    {
      int x = c->ox + (int) (ci % c->w), y = c->oy + (int) (ci / c->w);
      const float *kept;

      if (!c->active[ci])
        continue;
      kept = old != NULL && clean_cell (x, y, dirty) ? old_stencil (old, x, y) : NULL;
      if (kept != NULL)
        {
          memcpy (c->coef + ci * 9, kept, 9 * sizeof (float));
          continue;
        }
      made[ci] = 1;
      galerkin_stencil (f, c, ci, c->coef + ci * 9);
    }
  /* Rounding to float may break symmetry, and CG wants a symmetric preconditioner. A pair
   * with a kept cell keeps its mean: both of its stencils read only what that cell's did. */
  for (gsize ci = 0; ci < c->cells; ci++)
    for (int k = 0; k < 4; k++)
      if (c->active[ci] && c->active[ci + c->off[k]])
        {
          gsize cj = ci + c->off[k];
          float *mine = &c->coef[ci * 9 + k], *theirs = &c->coef[cj * 9 + 8 - k];

          if (made[ci] && made[cj])
            *mine = *theirs = 0.5f * (*mine + *theirs);
          else if (made[ci])
            *mine = *theirs;
          else if (made[cj])
            *theirs = *mine;
        }
}

static int
floor_half (int v)
{
  return v >= 0 ? v / 2 : -((1 - v) / 2);
}

/* The coarse cells that @dirty (fine coordinates) can change: those whose stencil or
 * mean reads there (clean_cell()), as a box in coarse coordinates. */
static CreaseBox
coarse_dirty (const CreaseBox *dirty)
{
  if (crease_box_empty (dirty))
    return *dirty;
  return (CreaseBox) { floor_half (dirty->x0 - 4), floor_half (dirty->y0 - 4),
                       floor_half (dirty->x1 + 4), floor_half (dirty->y1 + 4) };
}

static gboolean
factorise_coarsest (CreaseMultigrid *mg)
{
  const Level *l = &mg->levels[mg->n_levels - 1];
  g_autofree int *local = g_new (int, l->cells);
  cholmod_sparse *a;
  int *ap, *ai, n = 0, nz = 0;
  double *ax;
  gboolean ok;

  mg->coarse_cells = g_new (int, l->n_active);
  for (gsize c = 0; c < l->cells; c++)
    {
      local[c] = l->active[c] ? n : -1;
      if (l->active[c])
        mg->coarse_cells[n++] = (int) c;
    }
  a = cholmod_allocate_sparse (n, n, (gsize) n * 5, TRUE, TRUE, 1, CHOLMOD_REAL, &mg->common);
  if (a == NULL)
    return FALSE;
  ap = a->p;
  ai = a->i;
  ax = a->x;
  for (int j = 0; j < n; j++)
    {
      gsize c = mg->coarse_cells[j];

      ap[j] = nz;
      for (int k = 0; k < 4; k++)
        if (l->active[c + l->off[k]] && l->coef[c * 9 + k] != 0.0f)
          {
            ai[nz] = local[c + l->off[k]];
            ax[nz++] = l->coef[c * 9 + k];
          }
      ai[nz] = j;
      ax[nz++] = l->coef[c * 9 + 4];
    }
  ap[n] = nz;
  mg->factor = cholmod_analyze (a, &mg->common);
  ok = mg->factor != NULL && cholmod_factorize (a, mg->factor, &mg->common)
       && mg->common.status == CHOLMOD_OK;
  cholmod_free_sparse (&a, &mg->common);
  if (ok)
    mg->cb = cholmod_zeros (n, 1, CHOLMOD_REAL, &mg->common);
  return ok && mg->cb != NULL;
}

void
crease_multigrid_free (CreaseMultigrid *mg)
{
  if (mg == NULL)
    return;
  for (int l = 0; l < mg->n_levels; l++)
    level_clear (&mg->levels[l]);
  if (mg->factor != NULL)
    cholmod_free_factor (&mg->factor, &mg->common);
  if (mg->cb != NULL)
    cholmod_free_dense (&mg->cb, &mg->common);
  if (mg->cx != NULL)
    cholmod_free_dense (&mg->cx, &mg->common);
  if (mg->cy != NULL)
    cholmod_free_dense (&mg->cy, &mg->common);
  if (mg->ce != NULL)
    cholmod_free_dense (&mg->ce, &mg->common);
  cholmod_finish (&mg->common);
  g_free (mg->coarse_cells);
  g_free (mg->cell);
  g_free (mg->sol);
  g_free (mg->dir);
  g_free (mg->prod);
  g_free (mg);
}

int
crease_multigrid_levels (const CreaseMultigrid *mg)
{
  g_return_val_if_fail (mg != NULL, 0);
  return mg->n_levels;
}

CreaseMultigrid *
crease_multigrid_new (const guint8 *bm, int width, int height, const int *pixels, int n)
{
  return crease_multigrid_new_near (bm, width, height, pixels, n, NULL, NULL);
}

CreaseMultigrid *
crease_multigrid_new_near (const guint8 *bm, int width, int height, const int *pixels, int n,
                           const CreaseMultigrid *old, const CreaseBox *changed)
{
  CreaseMultigrid *mg;
  CreaseBox dirty = { 0, 0, -1, -1 };
  gsize cells;

  g_return_val_if_fail (bm != NULL && pixels != NULL && n > 0, NULL);
  g_return_val_if_fail (old == NULL || changed != NULL, NULL);

  mg = g_new0 (CreaseMultigrid, 1);
  mg->n = n;
  cholmod_start (&mg->common);
  mg->common.nmethods = 1;
  mg->common.method[0].ordering = CHOLMOD_AMD;
  mg->common.supernodal = CHOLMOD_SIMPLICIAL;
  build_fine (mg, bm, width, height, pixels);
  mg->n_levels = 1;
  /* A fine stencil reads its own pixel and its neighbours. */
  if (old != NULL && !crease_box_empty (changed))
    dirty = (CreaseBox) { changed->x0 - 1, changed->y0 - 1, changed->x1 + 1, changed->y1 + 1 };
  while (mg->n_levels < MAX_LEVELS && mg->levels[mg->n_levels - 1].n_active > COARSEST_MAX)
    {
      Level *f = &mg->levels[mg->n_levels - 1], *c = &mg->levels[mg->n_levels];
      const Level *kept = old != NULL && mg->n_levels < old->n_levels
                          ? &old->levels[mg->n_levels] : NULL;

      build_coarse (f, c, kept, &dirty);
      dirty = coarse_dirty (&dirty);
      mg->n_levels++;
      /* A mask that barely coarsens (thin strokes) is better left to the direct solve. */
      if (c->n_active == 0 || c->n_active > f->n_active * 3 / 4)
        {
          level_clear (c);
          mg->n_levels--;
          break;
        }
    }
  for (int k = 0; k < mg->n_levels; k++)
    {
      Level *l = &mg->levels[k];

      level_find_runs (l);
      for (gsize c = 0; c < l->cells; c++)
        if (l->active[c])
        {
          l->diag[c] = l->coef[c * 9 + 4];
          l->inv_diag[c] = 1.0 / l->diag[c];
        }
    }
  if (!factorise_coarsest (mg))
    {
      crease_multigrid_free (mg);
      return NULL;
    }
  if (mg->n_levels > 1)
    g_clear_pointer (&mg->levels[0].coef, g_free);
  cells = mg->levels[0].cells;
  mg->sol = g_new0 (double, cells);
  mg->res = mg->levels[0].b;   /* the V-cycle reads its input there */
  mg->dir = g_new0 (double, cells);
  mg->prod = g_new (double, cells);   /* written before read, on active cells */
  return mg;
}

static inline double
stencil_apply (const Level *l, const double *x, gsize c)
{
  const float *a = l->coef + c * 9;
  const int *o = l->off;

  return a[0] * x[c + o[0]] + a[1] * x[c + o[1]] + a[2] * x[c + o[2]]
         + a[3] * x[c + o[3]] + a[5] * x[c + o[5]] + a[6] * x[c + o[6]]
         + a[7] * x[c + o[7]] + a[8] * x[c + o[8]];
}

/* On level 0 every off-diagonal entry is -2 towards a BM neighbour and vectors are 0
 * elsewhere, so the stencil needs no coefficients: -2 times the sum of the 8 neighbours. */
static inline double
neighbour_sum (const Level *l, const double *x, gsize c)
{
  const int w = l->w;

  return x[c - w - 1] + x[c - w] + x[c - w + 1] + x[c - 1] + x[c + 1] + x[c + w - 1]
         + x[c + w] + x[c + w + 1];
}

/* The sum of the stencil's terms but the one towards @skip (3: west, 5: east). */
static inline double
stencil_apply_but (const Level *l, const double *x, gsize c, int skip)
{
  const float *a = l->coef + c * 9;
  const int *o = l->off;

  return a[0] * x[c + o[0]] + a[1] * x[c + o[1]] + a[2] * x[c + o[2]]
         + (skip == 3 ? a[5] * x[c + o[5]] : a[3] * x[c + o[3]])
         + a[6] * x[c + o[6]] + a[7] * x[c + o[7]] + a[8] * x[c + o[8]];
}

/* The neighbour sum but the neighbour at @skip (-1: west, 1: east). */
static inline double
neighbour_sum_but (const Level *l, const double *x, gsize c, int skip)
{
  const int w = l->w;

  return x[c - w - 1] + x[c - w] + x[c - w + 1] + x[c - skip] + x[c + w - 1] + x[c + w]
         + x[c + w + 1];
}

/* One Gauss-Seidel update of cell @c, whose neighbour at @skip was updated just before
 * (@prev): that term is added last, so that a sweep waits on one multiply-add a cell,
 * not on the whole stencil. */
static inline double
gauss_seidel_cell (const Level *l, gboolean fine, gsize c, int skip, double prev)
{
  const double *x = l->x;
  double inv = l->inv_diag[c];

  if (fine)
    return (l->b[c] + 2.0 * neighbour_sum_but (l, x, c, skip)) * inv + (2.0 * inv) * prev;
  return (l->b[c] - stencil_apply_but (l, x, c, skip == -1 ? 3 : 5)) * inv
         - (l->coef[c * 9 + (skip == -1 ? 3 : 5)] * inv) * prev;
}

static void
gauss_seidel_forward (const Level *l, gboolean fine)
{
  double *x = l->x;

  for (int r = 0; r < l->n_runs; r++)
    {
      gsize c0 = l->runs[2 * r], c1 = l->runs[2 * r + 1];
      double prev = x[c0 - 1];

      for (gsize c = c0; c < c1; c++)
        x[c] = prev = gauss_seidel_cell (l, fine, c, -1, prev);
    }
}

static void
gauss_seidel_backward (const Level *l, gboolean fine)
{
  double *x = l->x;

  for (int r = l->n_runs - 1; r >= 0; r--)
    {
      gsize c0 = l->runs[2 * r], c1 = l->runs[2 * r + 1];
      double prev = x[c1];

      for (gsize c = c1; c-- > c0;)
        x[c] = prev = gauss_seidel_cell (l, fine, c, 1, prev);
    }
}

/* out = b - M x on the active cells. */
static void
residual (const Level *l, gboolean fine, const double *x, const double *b, double *out)
{
  if (fine)
    {
      FOR_ACTIVE (l, c)
        out[c] = b[c] - l->diag[c] * x[c] + 2.0 * neighbour_sum (l, x, c);
      return;
    }
  FOR_ACTIVE (l, c)
    out[c] = b[c] - stencil_apply (l, x, c) - l->diag[c] * x[c];
}

/* out = M x on level 0; returns x · out. */
static double
apply_dot (const Level *l, const double *x, double *out)
{
  double s = 0.0;

  FOR_ACTIVE (l, c)
    {
      out[c] = l->diag[c] * x[c] - 2.0 * neighbour_sum (l, x, c);
      s += x[c] * out[c];
    }
  return s;
}

static void
solve_coarsest (CreaseMultigrid *mg, Level *l)
{
  double *b = mg->cb->x;
  const double *x;
  int n = l->n_active;

  for (int j = 0; j < n; j++)
    b[j] = l->b[mg->coarse_cells[j]];
  cholmod_solve2 (CHOLMOD_A, mg->factor, mg->cb, NULL, &mg->cx, NULL, &mg->cy, &mg->ce,
                  &mg->common);
  x = mg->cx->x;
  for (int j = 0; j < n; j++)
    l->x[mg->coarse_cells[j]] = x[j];
}

/* c->b = Pᵀ l->r. Along a run of coarse cells the fine cell moves by 2. */
static void
restrict_residual (const Level *l, Level *c)
{
  const int w = l->w;

  for (int r = 0; r < c->n_runs; r++)
    {
      gsize ci = c->runs[2 * r], f0 = fine_of (l, c, ci);

      for (; ci < (gsize) c->runs[2 * r + 1]; ci++, f0 += 2)
        {
          const float *pw = c->pw + ci * 9;
          const double *up = l->r + f0 - w, *mid = l->r + f0, *down = l->r + f0 + w;

          c->b[ci] = pw[0] * up[-1] + pw[1] * up[0] + pw[2] * up[1] + pw[3] * mid[-1]
                     + pw[4] * mid[0] + pw[5] * mid[1] + pw[6] * down[-1] + pw[7] * down[0]
                     + pw[8] * down[1];
        }
    }
}

/* l->x += P c->x; the weights are 0 towards inactive fine cells. */
static void
prolong (Level *l, const Level *c)
{
  for (int r = 0; r < c->n_runs; r++)
    {
      gsize ci = c->runs[2 * r], f0 = fine_of (l, c, ci);

      for (; ci < (gsize) c->runs[2 * r + 1]; ci++, f0 += 2)
        {
          const float *pw = c->pw + ci * 9;
          double v = c->x[ci];

          for (int d = 0; d < 9; d++)
            l->x[f0 + l->off[d]] += pw[d] * v;
        }
    }
}

/* One V-cycle on level @k: l->x ≈ M⁻¹ l->b. Forward sweeps before, backward after, so
 * the cycle is a symmetric operator. */
static void
v_cycle (CreaseMultigrid *mg, int k)
{
  Level *l = &mg->levels[k], *c;

  if (k == mg->n_levels - 1)
    {
      solve_coarsest (mg, l);
      return;
    }
  c = &mg->levels[k + 1];
  FOR_ACTIVE (l, i)
    l->x[i] = 0.0;
  for (int s = 0; s < SMOOTH_STEPS; s++)
    gauss_seidel_forward (l, k == 0);
  residual (l, k == 0, l->x, l->b, l->r);
  restrict_residual (l, c);
  v_cycle (mg, k + 1);
  prolong (l, c);
  for (int s = 0; s < SMOOTH_STEPS; s++)
    gauss_seidel_backward (l, k == 0);
}

static double
dot (const Level *l, const double *a, const double *b)
{
  double s = 0.0;

  FOR_ACTIVE (l, i)
    s += a[i] * b[i];
  return s;
}

/* PCG from x = @x (warm) or 0; the stop is relative to ‖b‖ either way, so that a warm
 * start ends as close to the solution as a cold one. */
static int
pcg (CreaseMultigrid *mg, const double *b, double *x, gboolean warm,
     GCancellable *cancellable, double tolerance, int max_iterations)
{
  Level *l0 = &mg->levels[0];
  double *z = l0->x, rz, b_norm = 0.0, stop, rr0 = 0.0;
  int it = 0;

  for (int j = 0; j < mg->n; j++)
    {
      mg->sol[mg->cell[j]] = warm ? x[j] : 0.0;
      b_norm += b[j] * b[j];
    }
  b_norm = sqrt (b_norm);
  /* CG would stop at once with x = 0; a factor's solve spreads the value that is not
   * finite, and the pipeline refuses the result: the same here. */
  if (!isfinite (b_norm))
    {
      for (int j = 0; j < mg->n; j++)
        x[j] = NAN;
      return 0;
    }
  if (warm)
    apply_dot (l0, mg->sol, mg->prod);
  for (int j = 0; j < mg->n; j++)
    {
      mg->res[mg->cell[j]] = warm ? b[j] - mg->prod[mg->cell[j]] : b[j];
      rr0 += mg->res[mg->cell[j]] * mg->res[mg->cell[j]];
    }
  stop = tolerance * b_norm;
  if (b_norm > 0.0 && sqrt (rr0) > stop)
    {
      v_cycle (mg, 0);
      FOR_ACTIVE (l0, i)
        mg->dir[i] = z[i];
      rz = dot (l0, mg->res, z);
      for (it = 1; it <= max_iterations; it++)
        {
          double alpha, beta, rz_next, rr = 0.0;

          alpha = rz / apply_dot (l0, mg->dir, mg->prod);
          FOR_ACTIVE (l0, i)
            {
              mg->sol[i] += alpha * mg->dir[i];
              mg->res[i] -= alpha * mg->prod[i];
              rr += mg->res[i] * mg->res[i];
            }
          if (sqrt (rr) <= stop)
            break;
          if (g_cancellable_is_cancelled (cancellable))
            {
              it = -2;
              break;
            }
          v_cycle (mg, 0);
          rz_next = dot (l0, mg->res, z);
          beta = rz_next / rz;
          FOR_ACTIVE (l0, i)
            mg->dir[i] = z[i] + beta * mg->dir[i];
          rz = rz_next;
        }
    }
  for (int j = 0; j < mg->n; j++)
    x[j] = mg->sol[mg->cell[j]];
  return it > max_iterations ? -1 : it;
}

int
crease_multigrid_solve (CreaseMultigrid *mg, const double *b, double *x, double tolerance,
                        int max_iterations)
{
  return pcg (mg, b, x, FALSE, NULL, tolerance, max_iterations);
}

int
crease_multigrid_solve_full (CreaseMultigrid *mg, const double *b, double *x, gboolean warm,
                             GCancellable *cancellable, double tolerance, int max_iterations)
{
  return pcg (mg, b, x, warm, cancellable, tolerance, max_iterations);
}
