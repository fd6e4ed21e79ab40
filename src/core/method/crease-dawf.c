/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §5 DaWF solver: components of BM, AᵀA in CSC form, cached CHOLMOD factors,
 * solve. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include "crease-dawf.h"

#include <string.h>
#include <suitesparse/cholmod.h>

#include "crease-dawf-internal.h"
#include "crease-dawf-private.h"
#include "crease-error.h"
#include "crease-multigrid.h"
#include "crease-parallel.h"

/* Components above this many unknowns use multigrid-preconditioned CG, cold runs too.
 * Measured cold, build and one solve (process CPU ms, discs, tests/tools/solve-probe):
 * 317 unknowns multigrid 0.14, CHOLMOD 0.12; 709: 0.31 and 0.60; 1961: 0.95 and 2.9;
 * 6361: 2.7 and 14.7; 20 081: 8.4 and 69. CHOLMOD re-solves a kept factor 3-4 times
 * faster (0.03 against 0.11 ms at 709 unknowns, 1.4 against 3.7 at 20 081), but its
 * factorisation costs 20-50 re-solves, and an edit to a component builds it again.
 * So a cold run stays on multigrid, and a solver reused for a new right-hand side on the
 * same BM (the editor's d0 and λ changes, a drag's previews;
 * crease_dawf_solver_set_factorise) factorises its multigrid components up to
 * RESOLVE_DIRECT_LIMIT then and keeps the factor, unless the editor had them factorised
 * while idle (crease_dawf_solver_factorise_idle, crease-dawf-idle.c). */
#define DIRECT_LIMIT_DEFAULT 500
/* The direct limit before multigrid took the cold runs (584f6a5): above it a
 * factorisation's memory and time grow faster than the re-solves it saves. */
#define RESOLVE_DIRECT_LIMIT 25000
/* Relative residual of the CG solve: agrees with CHOLMOD to < 2e-4 grey levels in the
 * tests (they require < 0.01). */
#define CG_TOLERANCE 1e-7
#define CG_MAX_ITERATIONS 200

/* The eight neighbours' offsets. */
static const int NB_DX[8] = { -1, 0, 1, -1, 1, -1, 0, 1 };
static const int NB_DY[8] = { -1, -1, -1, 0, 0, 1, 1, 1 };

static void
component_clear (Component *c, cholmod_common *common)
{
  g_free (c->pixels);
  for (int k = 0; k < N_KEPT; k++)
    {
      g_free (c->kept[k].b);
      g_free (c->kept[k].x);
    }
  crease_multigrid_free (c->mg);
  crease_dawf_idle_clear (&c->idle, common);
  if (c->factor != NULL)
    cholmod_free_factor (&c->factor, common);
  if (c->b != NULL)
    cholmod_free_dense (&c->b, common);
  if (c->x != NULL)
    cholmod_free_dense (&c->x, common);
  if (c->y_work != NULL)
    cholmod_free_dense (&c->y_work, common);
  if (c->e_work != NULL)
    cholmod_free_dense (&c->e_work, common);
}

void
crease_dawf_solver_free (CreaseDawfSolver *solver)
{
  if (solver == NULL)
    return;
  for (int c = 0; c < solver->n_components; c++)
    component_clear (&solver->components[c], &solver->common[0]);
  g_free (solver->components);
  g_free (solver->order);
  if (solver->common_started)
    {
      cholmod_finish (&solver->common[0]);
      cholmod_finish (&solver->common[1]);
    }
  g_free (solver->bm);
  g_free (solver->local);
  g_free (solver);
}

/* The index of @pixel among @pixels[lo, hi) (raster order), or -1. */
static int
find_pixel (const int *pixels, int lo, int hi, int pixel)
{
  int end = hi;

  while (lo < hi)
    {
      int mid = lo + (hi - lo) / 2;

      if (pixels[mid] < pixel)
        lo = mid + 1;
      else
        hi = mid;
    }
  return lo < end && pixels[lo] == pixel ? lo : -1;
}

/* AᵀA of one component of @n pixels @pixels as the upper triangle in CSC form, built
 * directly: in raster order the BM neighbours of pixel j with a smaller index are its four
 * preceding neighbours, already sorted. Per doc/algorithm.md §5 a BM–BM pair gives two
 * equations (-2 off the diagonal, 2 on it per BM neighbour) and a known neighbour one (1 on
 * the diagonal). With @local (the index map while the solver is built) BM is read from @bm;
 * without, the neighbours are looked up among @pixels: a component is 8-connected, so
 * every BM neighbour of its pixels is its own. */
static cholmod_sparse *
assemble_normal_matrix (const int *pixels, int n, int w, int h, const guint8 *bm,
                        const int *local, cholmod_common *common)
{
  cholmod_sparse *a = cholmod_allocate_sparse (n, n, (gsize) n * 5, TRUE, TRUE, 1,
                                               CHOLMOD_REAL, common);
  int *ap, *ai, nz = 0;
  double *ax;

  if (a == NULL)
    return NULL;
  ap = a->p;
  ai = a->i;
  ax = a->x;
  for (int j = 0; j < n; j++)
    {
      int pix = pixels[j], x = pix % w, y = pix / w;
      double diag = 0.0;

      ap[j] = nz;
      for (int k = 0; k < 8; k++)
        {
          int px = x + NB_DX[k], py = y + NB_DY[k], q, i;

          if (px < 0 || px >= w || py < 0 || py >= h)
            continue;
          q = py * w + px;
          if (local != NULL)
            i = bm[q] ? local[q] : -1;
          else
            i = k < 4 ? find_pixel (pixels, 0, j, q) : find_pixel (pixels, j + 1, n, q);
          if (i < 0)
            {
              diag += 1.0;
              continue;
            }
          diag += 2.0;
          if (k < 4)
            {
              ai[nz] = i;
              ax[nz] = -2.0;
              nz++;
            }
        }
      ai[nz] = j;
      ax[nz] = diag;
      nz++;
    }
  ap[n] = nz;
  return a;
}

/* Geometric nested dissection: on the 8-neighbour grid graph a full line of pixels
 * separates the two sides, so halving the bounding box across its longer side gives
 * near-optimal separators for free. On the masks painted here (discs, ellipses) AMD
 * made 3x the flops of this ordering. */
#define ND_LEAF 16

static void
nd_order (int *idx, int count, const int *pixels, int w, int *perm, int *pos)
{
  int x0 = G_MAXINT, x1 = -1, y0 = G_MAXINT, y1 = -1, lo = 0, i = 0, hi = count;
  gboolean split_x;
  int mid;

  if (count <= ND_LEAF)
    {
      memcpy (perm + *pos, idx, count * sizeof (int));
      *pos += count;
      return;
    }
  for (int k = 0; k < count; k++)
    {
      int x = pixels[idx[k]] % w, y = pixels[idx[k]] / w;

      x0 = MIN (x0, x);
      x1 = MAX (x1, x);
      y0 = MIN (y0, y);
      y1 = MAX (y1, y);
    }
  split_x = x1 - x0 >= y1 - y0;
  mid = split_x ? (x0 + x1) / 2 : (y0 + y1) / 2;
  /* Three-way partition: [0, lo) before the line, [lo, hi) on it, [hi, count) after. */
  while (i < hi)
    {
      int key = split_x ? pixels[idx[i]] % w : pixels[idx[i]] / w, t = idx[i];

      if (key < mid)
        {
          idx[i++] = idx[lo];
          idx[lo++] = t;
        }
      else if (key > mid)
        {
          idx[i] = idx[--hi];
          idx[hi] = t;
        }
      else
        i++;
    }
  nd_order (idx, lo, pixels, w, perm, pos);
  nd_order (idx + hi, count - hi, pixels, w, perm, pos);
  memcpy (perm + *pos, idx + lo, (hi - lo) * sizeof (int));
  *pos += hi - lo;
}

/* @a of the component of @n pixels @pixels, factorised in the order nd_order() gives. */
static cholmod_factor *
factorise_matrix (cholmod_sparse *a, const int *pixels, int n, int width,
                  cholmod_common *common)
{
  g_autofree int *idx = g_new (int, n);
  g_autofree int *perm = g_new (int, n);
  cholmod_factor *factor;
  int pos = 0;

  for (int j = 0; j < n; j++)
    idx[j] = j;
  nd_order (idx, n, pixels, width, perm, &pos);
  /* Below ~50 000 unknowns the supernodal BLAS calls are too small to pay, and
   * OpenBLAS threads spinning against our second thread made it slower still. */
  common->supernodal = n > 50000 ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
  factor = cholmod_analyze_p (a, perm, NULL, 0, common);
  if (factor != NULL && (!cholmod_factorize (a, factor, common) || common->status != CHOLMOD_OK))
    cholmod_free_factor (&factor, common);
  return factor;
}

cholmod_factor *
crease_dawf_factorise_pixels (const int *pixels, int n, int width, int height,
                              cholmod_common *common)
{
  cholmod_sparse *a = assemble_normal_matrix (pixels, n, width, height, NULL, NULL, common);
  cholmod_factor *factor;

  if (a == NULL)
    return NULL;
  factor = factorise_matrix (a, pixels, n, width, common);
  cholmod_free_sparse (&a, common);
  return factor;
}

/* With @indexed, while the solver is built (solver->local holds the index map). */
static gboolean
factorise_component (const CreaseDawfSolver *solver, Component *c, gboolean indexed,
                     cholmod_common *common)
{
  if (indexed)
    {
      cholmod_sparse *a = assemble_normal_matrix (c->pixels, c->n, solver->width,
                                                  solver->height, solver->bm, solver->local,
                                                  common);

      if (a == NULL)
        return FALSE;
      c->factor = factorise_matrix (a, c->pixels, c->n, solver->width, common);
      cholmod_free_sparse (&a, common);
    }
  else
    c->factor = crease_dawf_factorise_pixels (c->pixels, c->n, solver->width, solver->height,
                                              common);
  if (c->factor != NULL && c->b == NULL)
    c->b = cholmod_zeros (c->n, 1, CHOLMOD_REAL, common);
  return c->factor != NULL && c->b != NULL;
}

void
crease_dawf_setup_common (cholmod_common *common)
{
  cholmod_start (common);
  common->nmethods = 1;
  common->method[0].ordering = CHOLMOD_GIVEN;
  common->postorder = TRUE;
}

/* Runs @job on every component, largest first, on up to two threads, each with its own
 * cholmod_common (CHOLMOD is thread-safe that way). Returns the index of a failed
 * component, or -1. */
typedef gboolean (*ComponentJob) (CreaseDawfSolver *solver, Component *c,
                                  cholmod_common *common, gpointer data);

typedef struct {
  CreaseDawfSolver *solver;
  ComponentJob job;
  gpointer data;
  int next;                 /* atomic: next position in solver->order */
  int failed;               /* atomic: a failed component, or -1 */
} JobRun;

static void
job_loop (JobRun *run, cholmod_common *common)
{
  CreaseDawfSolver *solver = run->solver;

  for (;;)
    {
      int k = g_atomic_int_add (&run->next, 1), ci;

      if (k >= solver->n_components || g_atomic_int_get (&run->failed) >= 0)
        return;
      ci = solver->order[k];
      if (!run->job (solver, &solver->components[ci], common, run->data))
        g_atomic_int_compare_and_exchange (&run->failed, -1, ci);
    }
}

/* Worker @index of the parallel-for, with the CHOLMOD workspace of its own. */
static void
job_worker (guint index, guint n, gpointer data)
{
  JobRun *run = data;

  job_loop (run, &run->solver->common[index]);
}

/* Below this many unknowns in all, a second thread costs more than it saves. */
#define PARALLEL_MIN_UNKNOWNS 4000

static int
run_components (CreaseDawfSolver *solver, ComponentJob job, gpointer data)
{
  JobRun run = { solver, job, data, 0, -1 };
  guint workers = 1;

  /* two workspaces, so two workers at most: the components are few and uneven */
  if (solver->n_components > 1 && solver->unknowns >= PARALLEL_MIN_UNKNOWNS)
    workers = MIN (G_N_ELEMENTS (solver->common), crease_parallel_threads ());
  crease_parallel_for (workers, job_worker, &run);
  return run.failed;
}

static gboolean
factorise_job (CreaseDawfSolver *solver, Component *c, cholmod_common *common,
               gpointer data)
{
  int *status = data;

  if (c->factor != NULL || c->mg != NULL)
    return TRUE;   /* taken over from the previous solver */
  if ((gsize) c->n > solver->direct_limit)
    {
      c->mg = crease_multigrid_new_near (solver->bm, solver->width, solver->height, c->pixels,
                                         c->n, c->near, &solver->changed);
      c->b = cholmod_zeros (c->n, 1, CHOLMOD_REAL, common);
      c->x = cholmod_zeros (c->n, 1, CHOLMOD_REAL, common);
      if (c->mg != NULL && c->b != NULL && c->x != NULL)
        return TRUE;
    }
  else if (factorise_component (solver, c, TRUE, common))
    return TRUE;
  g_atomic_int_set (status, common->status);
  return FALSE;
}

/* Fails when a component has no known neighbour. As the image grid is connected, that
 * happens exactly when BM covers the whole image. */
static gboolean
check_known_neighbours (const CreaseLabels *labels, GError **error)
{
  gsize n = (gsize) labels->width * labels->height;
  gboolean present[256] = { FALSE };
  gulong n_present = 0;
  GString *names;

  for (gsize i = 0; i < n; i++)
    {
      if (labels->data[i] == 0)
        return TRUE;
      present[labels->data[i]] = TRUE;
    }
  names = g_string_new (NULL);
  for (int r = 1; r < 256; r++)
    if (present[r])
      {
        g_string_append_printf (names, "%s%d", names->len > 0 ? ", " : "", r);
        n_present++;
      }
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_REGIONS,
               g_dngettext (GETTEXT_PACKAGE,
                            "Region %s covers the whole image, touching every border with no "
                            "unpainted pixel beside it: the system has no unique solution; "
                            "leave unpainted pixels around it",
                            "Regions %s cover the whole image, touching every border with no "
                            "unpainted pixel beside them: the system has no unique solution; "
                            "leave unpainted pixels around them", n_present),
               names->str);
  g_string_free (names, TRUE);
  return FALSE;
}

CreaseDawfSolver *
crease_dawf_solver_new (const CreaseLabels *labels, GError **error)
{
  return crease_dawf_solver_new_full (labels, DIRECT_LIMIT_DEFAULT, error);
}

static CreaseDawfSolver *
solver_build (const CreaseLabels *labels, CreaseDawfSolver *previous, gsize direct_limit,
              GError **error);

CreaseDawfSolver *
crease_dawf_solver_new_full (const CreaseLabels *labels, gsize direct_limit, GError **error)
{
  return solver_build (labels, NULL, direct_limit, error);
}

CreaseDawfSolver *
crease_dawf_solver_new_from (const CreaseLabels *labels, CreaseDawfSolver *previous,
                             gboolean iterative, GError **error)
{
  g_return_val_if_fail (previous != NULL, NULL);
  if (previous->width != labels->width || previous->height != labels->height)
    return solver_build (labels, NULL, iterative ? 0 : DIRECT_LIMIT_DEFAULT, error);
  return solver_build (labels, previous, iterative ? 0 : DIRECT_LIMIT_DEFAULT, error);
}

void
crease_dawf_solver_set_warm_starts (CreaseDawfSolver *solver, gboolean warm)
{
  g_return_if_fail (solver != NULL);
  solver->warm_starts = warm;
}

void
crease_dawf_solver_set_factorise (CreaseDawfSolver *solver, gboolean factorise)
{
  g_return_if_fail (solver != NULL);
  solver->factorise = factorise;
}

static void
drop_kept (Component *c)
{
  for (int k = 0; k < N_KEPT; k++)
    {
      g_clear_pointer (&c->kept[k].b, g_free);
      g_clear_pointer (&c->kept[k].x, g_free);
    }
  c->kept_next = 0;
}

/* What an earlier idle work left of @c's factor: taken once made, let go once dropped (it
 * was stopped before it); FALSE while it waits or is in the making. */
static gboolean
idle_settled (Component *c, cholmod_common *common)
{
  cholmod_factor *factor;

  if (c->idle == NULL)
    return TRUE;
  if ((factor = crease_dawf_idle_take (&c->idle, common)) != NULL)
    {
      c->factor = factor;
      drop_kept (c);
    }
  return c->idle == NULL;
}

void
crease_dawf_solver_factorise_idle (CreaseDawfSolver *solver, GCancellable *cancellable)
{
  g_autofree CreaseDawfIdle **idles = NULL;
  int n = 0;

  g_return_if_fail (solver != NULL);
  idles = g_new (CreaseDawfIdle *, solver->n_components);
  for (int k = 0; k < solver->n_components; k++)
    {
      Component *c = &solver->components[solver->order[k]];

      if (c->mg == NULL || !idle_settled (c, &solver->common[0]) || c->factor != NULL
          || (gsize) c->n > RESOLVE_DIRECT_LIMIT)
        continue;
      c->idle = crease_dawf_idle_new (c->pixels, c->n, solver->width, solver->height);
      idles[n++] = c->idle;
    }
  if (n > 0)
    crease_dawf_idle_start (idles, n, cancellable);
}

int
crease_dawf_solver_factors (const CreaseDawfSolver *solver)
{
  int count = 0;

  g_return_val_if_fail (solver != NULL, 0);
  for (int c = 0; c < solver->n_components; c++)
    count += solver->components[c].factor != NULL;
  return count;
}

void
crease_dawf_solver_set_cancellable (CreaseDawfSolver *solver, GCancellable *cancellable)
{
  g_return_if_fail (solver != NULL);
  solver->cancellable = cancellable;
}

static CreaseDawfSolver *
solver_build (const CreaseLabels *labels, CreaseDawfSolver *previous, gsize direct_limit,
              GError **error)
{
  g_autoptr (CreaseDawfSolver) solver = NULL;
  int failed, status = CHOLMOD_OK;
  gint64 start = g_get_monotonic_time (), mid;
  gsize n;

  g_return_val_if_fail (labels != NULL && labels->data != NULL, NULL);
  g_return_val_if_fail (labels->width > 0 && labels->height > 0, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  n = (gsize) labels->width * labels->height;
  solver = g_new0 (CreaseDawfSolver, 1);
  solver->width = labels->width;
  solver->height = labels->height;
  solver->direct_limit = direct_limit;
  solver->bm = g_new (guint8, n);
  solver->unknowns = crease_dawf_copy_bm (labels->data, n, solver->bm);
  if (solver->unknowns == 0)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_REGIONS,
                   _("The region map is empty: paint a wrinkle region first"));
      return NULL;
    }
  if (!check_known_neighbours (labels, error))
    return NULL;

  crease_dawf_setup_common (&solver->common[0]);
  crease_dawf_setup_common (&solver->common[1]);
  solver->common_started = TRUE;

  /* The previous solver's plane: its pages are mapped already. */
  if (previous != NULL)
    solver->local = g_steal_pointer (&previous->local);
  if (solver->local == NULL)
    solver->local = g_new (int, n);
  crease_dawf_find_components (solver, previous);
  if (previous != NULL)
    {
      crease_dawf_take_over (solver, previous);
      crease_dawf_find_near_hierarchies (solver, previous);
    }
  mid = g_get_monotonic_time ();
  failed = run_components (solver, factorise_job, &status);
  if (failed >= 0)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   _("Cannot factorise the DaWF system of %d unknowns (CHOLMOD status %d): "
                   "out of memory or a numerical failure; try a smaller region"),
                   solver->components[failed].n, status);
      return NULL;
    }
  if (previous != NULL)
    crease_dawf_seed_from (solver, previous);
  g_debug ("DaWF: %zu unknowns in %d components: %.1f ms to find them, %.1f ms to factorise",
           solver->unknowns, solver->n_components, (mid - start) / 1000.0,
           (g_get_monotonic_time () - mid) / 1000.0);
  return g_steal_pointer (&solver);
}

gboolean
crease_dawf_solver_matches (const CreaseDawfSolver *solver, const CreaseLabels *labels)
{
  gsize n;

  g_return_val_if_fail (solver != NULL && labels != NULL, FALSE);
  if (labels->width != solver->width || labels->height != solver->height)
    return FALSE;
  n = (gsize) labels->width * labels->height;
  for (gsize i = 0; i < n; i++)
    {
      guint64 a, b;

      /* Called before every solve of the pipeline: skip words unpainted in both. */
      if ((i & 7) == 0 && i + 8 <= n)
        {
          memcpy (&a, labels->data + i, 8);
          memcpy (&b, solver->bm + i, 8);
          if ((a | b) == 0)
            {
              i += 7;
              continue;
            }
        }
      if ((labels->data[i] > 0) != solver->bm[i])
        return FALSE;
    }
  return TRUE;
}

int
crease_dawf_solver_reused (const CreaseDawfSolver *solver)
{
  int count = 0;

  g_return_val_if_fail (solver != NULL, 0);
  for (int c = 0; c < solver->n_components; c++)
    count += solver->components[c].reused;
  return count;
}

gsize
crease_dawf_solver_unknowns (const CreaseDawfSolver *solver)
{
  g_return_val_if_fail (solver != NULL, 0);
  return solver->unknowns;
}

int
crease_dawf_solver_components (const CreaseDawfSolver *solver)
{
  g_return_val_if_fail (solver != NULL, 0);
  return solver->n_components;
}

/* Aᵀb for the offset x = l - tn, which the same AᵀA maps to Aᵀ(b - A tn): each equation
 * becomes x_p - x_i = λ_i (D_p - D_i) with D = se - sn and x = 0 off BM, so tn drops
 * out and, summing both equations of a BM pair,
 *   (Aᵀb)_i = Σ_{p in BM} (λ_i + λ_p)(D_i - D_p) + Σ_{p known} λ_i (D_i - D_p). */
static void
assemble_rhs (const CreaseDawfSolver *solver, const Component *c, const float *sn,
              const float *se, const float *lambda, double *b)
{
  int w = solver->width, h = solver->height;

  for (int j = 0; j < c->n; j++)
    {
      int pix = c->pixels[j], x = pix % w, y = pix / w;
      double d_i = (double) se[pix] - sn[pix], l_i = lambda[pix], sum = 0.0;

      for (int k = 0; k < 8; k++)
        {
          int px = x + NB_DX[k], py = y + NB_DY[k], q;
          double diff;

          if (px < 0 || px >= w || py < 0 || py >= h)
            continue;
          q = py * w + px;
          diff = d_i - ((double) se[q] - sn[q]);
          sum += solver->bm[q] ? (l_i + lambda[q]) * diff : l_i * diff;
        }
      b[j] = sum;
    }
}

typedef struct {
  const float *sn, *se, *lambda;
} SolveData;

/* A kept solution of the b in c->b that this solve may give instead of solving:
 * the factor's for the same b; multigrid's when it was solved from 0, or this solve
 * starts warm (a solution of b is then as good a start as any, and the stop is met). */
static const Kept *
find_kept (const Component *c, gboolean cold)
{
  for (int k = 0; k < N_KEPT; k++)
    {
      const Kept *kept = &c->kept[k];

      if (kept->b == NULL || (c->factor == NULL && cold && !kept->cold))
        continue;
      if (memcmp (kept->b, c->b->x, sizeof (double) * c->n) == 0)
        return kept;
    }
  return NULL;
}

static void
keep_solution (Component *c, gboolean cold)
{
  Kept *kept = &c->kept[c->kept_next];

  if (kept->b == NULL)
    {
      kept->b = g_new (double, c->n);
      kept->x = g_new (double, c->n);
    }
  memcpy (kept->b, c->b->x, sizeof (double) * c->n);
  memcpy (kept->x, c->x->x, sizeof (double) * c->n);
  kept->cold = cold;
  c->kept_next = (c->kept_next + 1) % N_KEPT;
}

static gboolean
solve_component (CreaseDawfSolver *solver, Component *c, gboolean cold, cholmod_common *common)
{
  if (c->factor == NULL)
    {
      c->iterations = crease_multigrid_solve_full (c->mg, c->b->x, c->x->x, !cold,
                                                   solver->cancellable, CG_TOLERANCE,
                                                   CG_MAX_ITERATIONS);
      c->warm = c->iterations >= 0;
      return c->iterations >= 0;
    }
  if (g_cancellable_is_cancelled (solver->cancellable))
    return FALSE;
  c->iterations = 0;
  c->warm = c->mg != NULL;
  return cholmod_solve2 (CHOLMOD_A, c->factor, c->b, NULL, &c->x, NULL, &c->y_work,
                         &c->e_work, common);
}

/* A multigrid component takes the factor made while idle, if it is made, or one solved
 * again on a reused solver is factorised now (see DIRECT_LIMIT_DEFAULT): its multigrid
 * solutions kept are let go, so that the results from here on are the factor's. The
 * hierarchy stays, for the next edit's build. */
static gboolean
factorise_for_resolves (CreaseDawfSolver *solver, Component *c, cholmod_common *common)
{
  if (c->factor != NULL)
    return TRUE;
  if (c->idle != NULL && (c->factor = crease_dawf_idle_take (&c->idle, common)) != NULL)
    {
      drop_kept (c);
      return TRUE;
    }
  /* a b solved before is solved again from 0 only (after warm previews): not a re-solve */
  if (!solver->factorise || (gsize) c->n > RESOLVE_DIRECT_LIMIT || find_kept (c, FALSE) != NULL)
    return TRUE;
  /* in the making while idle: multigrid this once rather than a second factorisation */
  if (c->idle != NULL && !crease_dawf_idle_drop (&c->idle, common))
    return TRUE;
  if (g_cancellable_is_cancelled (solver->cancellable))
    return FALSE;
  if (!factorise_component (solver, c, FALSE, common))
    return FALSE;
  g_debug ("DaWF: factorised a component of %d unknowns for its re-solves", c->n);
  drop_kept (c);
  return TRUE;
}

static gboolean
solve_job (CreaseDawfSolver *solver, Component *c, cholmod_common *common, gpointer data)
{
  SolveData *d = data;
  gboolean cold = c->factor != NULL || !(solver->warm_starts && c->warm);
  const Kept *kept;

  assemble_rhs (solver, c, d->sn, d->se, d->lambda, c->b->x);
  kept = find_kept (c, cold);
  if (kept != NULL)
    {
      if (c->x == NULL)
        c->x = cholmod_zeros (c->n, 1, CHOLMOD_REAL, common);
      if (c->x == NULL)
        return FALSE;
      memcpy (c->x->x, kept->x, sizeof (double) * c->n);
      c->iterations = 0;
      c->warm = c->mg != NULL;
      c->reused = TRUE;
      return TRUE;
    }
  c->reused = FALSE;
  if (!factorise_for_resolves (solver, c, common))
    return FALSE;
  cold = cold || c->factor != NULL;
  if (!solve_component (solver, c, cold, common))
    return FALSE;
  keep_solution (c, cold);
  return TRUE;
}

static gboolean
solve_into (CreaseDawfSolver *solver, const float *sn, const float *se, const float *tn,
            const float *lambda, float *y_out, gboolean off_bm, GError **error)
{
  SolveData data = { sn, se, lambda };
  gint64 start = g_get_monotonic_time ();
  int failed, iterations = 0;
  gsize n;

  g_return_val_if_fail (solver != NULL, FALSE);
  g_return_val_if_fail (sn != NULL && se != NULL && tn != NULL && lambda != NULL, FALSE);
  g_return_val_if_fail (y_out != NULL, FALSE);
  g_return_val_if_fail (error == NULL || *error == NULL, FALSE);

  n = (gsize) solver->width * solver->height;
  failed = run_components (solver, solve_job, &data);
  if (failed >= 0 && g_cancellable_set_error_if_cancelled (solver->cancellable, error))
    return FALSE;
  if (failed >= 0)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   _("Cannot solve the DaWF system of %d unknowns: the iterative solve "
                   "did not converge"),
                   solver->components[failed].n);
      return FALSE;
    }
  /* Written only now, so that y_out may alias tn. */
  if (off_bm && y_out != tn)
    memcpy (y_out, tn, n * sizeof (float));
  for (int ci = 0; ci < solver->n_components; ci++)
    {
      Component *c = &solver->components[ci];
      const double *x = c->x->x;

      for (int j = 0; j < c->n; j++)
        y_out[c->pixels[j]] = (float) (tn[c->pixels[j]] + x[j]);
      iterations = MAX (iterations, c->iterations);
    }
  g_debug ("DaWF: solved %zu unknowns in %.1f ms, at most %d CG iterations",
           solver->unknowns, (g_get_monotonic_time () - start) / 1000.0, iterations);
  return TRUE;
}

gboolean
crease_dawf_solve (CreaseDawfSolver *solver, const float *sn, const float *se,
                   const float *tn, const float *lambda, float *y_out, GError **error)
{
  return solve_into (solver, sn, se, tn, lambda, y_out, TRUE, error);
}

gboolean
crease_dawf_solve_on_bm (CreaseDawfSolver *solver, const float *sn, const float *se,
                         const float *tn, const float *lambda, float *y_out, GError **error)
{
  return solve_into (solver, sn, se, tn, lambda, y_out, FALSE, error);
}
