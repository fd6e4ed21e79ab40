/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests for what the DaWF solver keeps: a component whose right-hand side is the same to
 * the bit is given its last solution, and after an edit only the components near it are
 * found again; each result equals a fresh solver's. */
#include "config.h"

#include <string.h>

#include "crease-dawf-internal.h"
#include "crease-dawf-private.h"

static const gsize DIRECT = G_MAXSIZE, ITERATIVE = 0;

#define W 200
#define H 140
#define N ((gsize) W * H)

typedef struct {
  CreaseLabels *labels;
  float *sn, *se, *tn, *lambda, *y, *y_fresh;
} Fixture;

static void
fixture_init (Fixture *f)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (41);

  f->labels = crease_labels_new (W, H);
  f->sn = g_new (float, N);
  f->se = g_new (float, N);
  f->tn = g_new (float, N);
  f->lambda = g_new (float, N);
  f->y = g_new (float, N);
  f->y_fresh = g_new (float, N);
  for (gsize i = 0; i < N; i++)
    {
      f->sn[i] = (float) g_rand_double_range (rand, 0, 255);
      f->tn[i] = (float) g_rand_double_range (rand, 0, 255);
      f->se[i] = f->sn[i] + (float) g_rand_double_range (rand, -30, 30);
      f->lambda[i] = (float) g_rand_double_range (rand, 0.3, 2.0);
    }
  /* Three regions far apart, 4 000 unknowns each: x in [10, 50), [80, 120), [150, 190). */
  for (int y = 20; y < 120; y++)
    for (int x = 0; x < W; x++)
      if ((x >= 10 && x < 50) || (x >= 80 && x < 120) || (x >= 150 && x < 190))
        f->labels->data[y * W + x] = 1 + x / 70;
}

static void
fixture_clear (Fixture *f)
{
  crease_labels_free (f->labels);
  g_free (f->sn);
  g_free (f->se);
  g_free (f->tn);
  g_free (f->lambda);
  g_free (f->y);
  g_free (f->y_fresh);
}

/* Solves with @solver, expecting @reused components to be given their kept solution, and
 * compares with a fresh solver of the same path, to the bit. */
static void
solve_and_compare (Fixture *f, CreaseDawfSolver *solver, gsize limit, int reused)
{
  g_autoptr (CreaseDawfSolver) fresh = crease_dawf_solver_new_full (f->labels, limit, NULL);
  g_autoptr (GError) error = NULL;

  g_assert_true (crease_dawf_solve (solver, f->sn, f->se, f->tn, f->lambda, f->y, &error));
  g_assert_no_error (error);
  g_assert_cmpint (crease_dawf_solver_reused (solver), ==, reused);
  g_assert_true (crease_dawf_solve (fresh, f->sn, f->se, f->tn, f->lambda, f->y_fresh, &error));
  g_assert_cmpint (crease_dawf_solver_reused (fresh), ==, 0);
  g_assert_true (memcmp (f->y, f->y_fresh, N * sizeof (float)) == 0);
}

/* Each input a component's right-hand side reads, changed for one component, has only
 * that one solved again: F_se beside it (a known neighbour, outside BM), λ inside it. tn
 * is not in the right-hand side, so a new tn keeps every solution. */
static void
test_changed_inputs (gconstpointer data)
{
  gsize limit = *(const gsize *) data;
  Fixture f;
  g_autoptr (CreaseDawfSolver) solver = NULL;

  fixture_init (&f);
  solver = crease_dawf_solver_new_full (f.labels, limit, NULL);
  g_assert_nonnull (solver);
  g_assert_cmpint (crease_dawf_solver_components (solver), ==, 3);
  solve_and_compare (&f, solver, limit, 0);
  solve_and_compare (&f, solver, limit, 3);
  f.se[60 * W + 79] += 4.0f;
  solve_and_compare (&f, solver, limit, 2);
  f.lambda[70 * W + 170] *= 1.5f;
  solve_and_compare (&f, solver, limit, 2);
  for (gsize i = 0; i < N; i++)
    f.tn[i] = 255.0f - f.tn[i];
  solve_and_compare (&f, solver, limit, 3);
  fixture_clear (&f);
}

/* A run bounded in range solves each run twice, with λ and with a lowered λ: both are
 * kept, so the next run with the same two solves neither again. */
static void
test_two_kept (gconstpointer data)
{
  gsize limit = *(const gsize *) data;
  Fixture f;
  g_autoptr (CreaseDawfSolver) solver = NULL;
  g_autofree float *lowered = NULL;

  fixture_init (&f);
  solver = crease_dawf_solver_new_full (f.labels, limit, NULL);
  solve_and_compare (&f, solver, limit, 0);
  lowered = g_memdup2 (f.lambda, N * sizeof (float));
  for (gsize i = 0; i < N; i++)
    f.lambda[i] *= f.labels->data[i] == 2 ? 0.5f : 1.0f;
  solve_and_compare (&f, solver, limit, 2);
  memcpy (f.lambda, lowered, N * sizeof (float));
  solve_and_compare (&f, solver, limit, 3);
  fixture_clear (&f);
}

/* A warm multigrid solve stops near, not at, what a solve from 0 gives: an exact solve
 * (warm starts off) of the same right-hand side solves again, from 0. */
static void
test_warm_not_kept_cold (void)
{
  Fixture f;
  g_autoptr (CreaseDawfSolver) solver = NULL;

  fixture_init (&f);
  solver = crease_dawf_solver_new_full (f.labels, ITERATIVE, NULL);
  solve_and_compare (&f, solver, ITERATIVE, 0);
  crease_dawf_solver_set_warm_starts (solver, TRUE);
  f.lambda[50 * W + 30] *= 1.5f;
  g_assert_true (crease_dawf_solve (solver, f.sn, f.se, f.tn, f.lambda, f.y, NULL));
  g_assert_cmpint (crease_dawf_solver_reused (solver), ==, 2);
  crease_dawf_solver_set_warm_starts (solver, FALSE);
  solve_and_compare (&f, solver, ITERATIVE, 2);
  /* And a solution from 0 is as good a warm start as any. */
  crease_dawf_solver_set_warm_starts (solver, TRUE);
  g_assert_true (crease_dawf_solve (solver, f.sn, f.se, f.tn, f.lambda, f.y, NULL));
  g_assert_cmpint (crease_dawf_solver_reused (solver), ==, 3);
  fixture_clear (&f);
}

/* The kept solutions move with their components to the solver of an edited map (whose
 * edited component is solved by multigrid: compared on the others). */
static void
test_kept_across_edit (void)
{
  Fixture f;
  g_autoptr (CreaseDawfSolver) solver = NULL;
  g_autoptr (CreaseDawfSolver) fresh = NULL;
  CreaseDawfSolver *next;

  fixture_init (&f);
  solver = crease_dawf_solver_new_full (f.labels, DIRECT, NULL);
  solve_and_compare (&f, solver, DIRECT, 0);
  for (int y = 50; y < 58; y++)
    for (int x = 117; x < 121; x++)
      f.labels->data[y * W + x] = 2;
  next = crease_dawf_solver_new_from (f.labels, solver, TRUE, NULL);
  g_assert_nonnull (next);
  crease_dawf_solver_free (g_steal_pointer (&solver));
  solver = next;
  g_assert_true (crease_dawf_solve (solver, f.sn, f.se, f.tn, f.lambda, f.y, NULL));
  g_assert_cmpint (crease_dawf_solver_reused (solver), ==, 2);
  fresh = crease_dawf_solver_new_full (f.labels, DIRECT, NULL);
  g_assert_true (crease_dawf_solve (fresh, f.sn, f.se, f.tn, f.lambda, f.y_fresh, NULL));
  for (gsize i = 0; i < N; i++)
    if (f.labels->data[i] != 2)
      g_assert_true (memcmp (&f.y[i], &f.y_fresh[i], sizeof (float)) == 0);
  fixture_clear (&f);
}

static void
paint_disc (CreaseLabels *l, int cx, int cy, int r, guint8 value)
{
  for (int y = MAX (0, cy - r); y <= MIN (l->height - 1, cy + r); y++)
    for (int x = MAX (0, cx - r); x <= MIN (l->width - 1, cx + r); x++)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r)
        l->data[y * l->width + x] = value;
}

/* Steps 150 to 152 of test_components_near(): a corner cleared, two discs of region 2
 * joined by a one-pixel neck painted in it, the neck erased: a split whatever the random
 * dabs did. FALSE on the other steps. */
static gboolean
neck_step (CreaseLabels *l, int step, guint8 *value)
{
  if (step < 150 || step > 152)
    return FALSE;
  *value = step == 151 ? 2 : 0;
  if (step == 151)
    {
      paint_disc (l, 10, 12, 6, 2);
      paint_disc (l, 34, 12, 6, 2);
    }
  for (int y = 0; y < 28; y++)
    for (int x = 0; x < 48; x++)
      if (step == 150 || (step == 151 && y == 12 && x > 16 && x < 28)
          || (step == 152 && x >= 20 && x < 24))
        l->data[y * l->width + x] = *value;
  return TRUE;
}

/* Random dabs and erases that grow, merge, split and remove components, on the border
 * too: the solver built from the last one has the components of a fresh one, pixel for
 * pixel, and solves to the same bits. */
static void
test_components_near (void)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (23);
  Fixture f;
  g_autoptr (CreaseDawfSolver) solver = NULL;
  g_autofree int *near = g_new (int, N), *all = g_new (int, N);
  int merged = 0, split = 0;

  fixture_init (&f);
  memset (f.labels->data, 0, N);
  for (int k = 0; k < 8; k++)
    {
      int x = g_rand_int_range (rand, 0, W), y = g_rand_int_range (rand, 0, H);

      paint_disc (f.labels, x, y, g_rand_int_range (rand, 3, 12), 1 + k % 3);
    }
  solver = crease_dawf_solver_new (f.labels, NULL);
  for (int step = 0; step < 300; step++)
    {
      g_autoptr (CreaseDawfSolver) fresh = NULL;
      int before = crease_dawf_solver_components (solver);
      CreaseDawfSolver *next;
      guint8 value = g_rand_boolean (rand) ? 1 + g_rand_int_range (rand, 0, 3) : 0;
      /* drawn one by one: the order of a call's arguments is the compiler's */
      int x = g_rand_int_range (rand, -5, W + 5), y = g_rand_int_range (rand, -5, H + 5);

      if (!neck_step (f.labels, step, &value))
        paint_disc (f.labels, x, y, g_rand_int_range (rand, 0, 7), value);
      f.labels->data[(H / 2) * W + W / 2] = 1;   /* never empty */
      next = crease_dawf_solver_new_from (f.labels, solver, FALSE, NULL);
      g_assert_nonnull (next);
      crease_dawf_solver_free (g_steal_pointer (&solver));
      solver = next;
      fresh = crease_dawf_solver_new (f.labels, NULL);
      crease_dawf_solver_first_pixels (solver, near);
      crease_dawf_solver_first_pixels (fresh, all);
      g_assert_true (memcmp (near, all, N * sizeof (int)) == 0);
      g_assert_cmpint (crease_dawf_solver_components (solver), ==,
                       crease_dawf_solver_components (fresh));
      merged += value > 0 && crease_dawf_solver_components (solver) < before;
      split += value == 0 && crease_dawf_solver_components (solver) > before;
      if (step % 25 == 0)
        {
          g_assert_true (crease_dawf_solve (solver, f.sn, f.se, f.tn, f.lambda, f.y, NULL));
          g_assert_true (crease_dawf_solve (fresh, f.sn, f.se, f.tn, f.lambda, f.y_fresh, NULL));
          g_assert_true (memcmp (f.y, f.y_fresh, N * sizeof (float)) == 0);
        }
    }
  g_test_message ("%d dabs merged components, %d erases split one", merged, split);
  g_assert_cmpint (merged, >, 0);
  g_assert_cmpint (split, >, 0);
  fixture_clear (&f);
}

/* A hierarchy built anew starts from @previous's solution on the pixels it had, 0 on the
 * others (seed_from()). */
static void
assert_seeded (const CreaseDawfSolver *next, const CreaseDawfSolver *previous)
{
  g_autofree float *was = g_new0 (float, N);

  for (int k = 0; k < previous->n_components; k++)
    {
      const Component *old = &previous->components[k];

      for (int j = 0; j < old->n && old->x != NULL && (old->mg == NULL || old->warm); j++)
        was[old->pixels[j]] = (float) ((const double *) old->x->x)[j];
    }
  for (int k = 0; k < next->n_components; k++)
    {
      const Component *c = &next->components[k];

      for (int j = 0; c->near != NULL && j < c->n; j++)
        g_assert_cmpfloat (((const double *) c->x->x)[j], ==, was[c->pixels[j]]);
    }
}

/* Dabs and erases inside, across and beside one large region (three grids), and one
 * that joins a second region to it: each new hierarchy, its coarse stencils copied from
 * the last one's where nothing they read changed, solves from 0 to the bits of a fresh
 * hierarchy's, and starts from the last solution where it had pixels. */
static void
test_hierarchy_near (void)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (57);
  Fixture f;
  g_autoptr (CreaseDawfSolver) solver = NULL;
  int built_near = 0, deep = 0;

  fixture_init (&f);
  memset (f.labels->data, 0, N);
  for (int y = 10; y < 130; y++)
    for (int x = 10; x < 150; x++)
      f.labels->data[y * W + x] = 1 + (x > 80);
  paint_disc (f.labels, 180, 70, 8, 3);
  solver = crease_dawf_solver_new_full (f.labels, ITERATIVE, NULL);
  g_assert_true (crease_dawf_solve (solver, f.sn, f.se, f.tn, f.lambda, f.y, NULL));
  for (int step = 0; step < 40; step++)
    {
      g_autoptr (CreaseDawfSolver) fresh = NULL;
      CreaseDawfSolver *next;

      if (step == 30)
        for (int x = 148; x < 176; x++)
          f.labels->data[70 * W + x] = 1;
      else
        {
          int x = g_rand_int_range (rand, 0, 170), y = g_rand_int_range (rand, 0, H);
          int r = g_rand_int_range (rand, 2, 14);

          paint_disc (f.labels, x, y, r, g_rand_int_range (rand, 0, 4) ? 1 : 0);
        }
      next = crease_dawf_solver_new_from (f.labels, solver, TRUE, NULL);
      g_assert_nonnull (next);
      for (int k = 0; k < next->n_components; k++)
        {
          built_near += next->components[k].near != NULL;
          deep += next->components[k].near != NULL
                  && crease_multigrid_levels (next->components[k].mg) >= 3;
        }
      assert_seeded (next, solver);
      crease_dawf_solver_free (g_steal_pointer (&solver));
      solver = next;
      fresh = crease_dawf_solver_new_full (f.labels, ITERATIVE, NULL);
      g_assert_true (crease_dawf_solve (solver, f.sn, f.se, f.tn, f.lambda, f.y, NULL));
      g_assert_true (crease_dawf_solve (fresh, f.sn, f.se, f.tn, f.lambda, f.y_fresh, NULL));
      g_assert_true (memcmp (f.y, f.y_fresh, N * sizeof (float)) == 0);
    }
  g_test_message ("%d hierarchies built from the last, %d of three grids or more", built_near,
                  deep);
  g_assert_cmpint (built_near, >=, 15);
  g_assert_cmpint (deep, >=, 15);
  fixture_clear (&f);
}

/* Solves @solver and a fresh one of @limit, and compares them, to the bit, on the pixels
 * of region @region (0: all). */
static void
compare_region (Fixture *f, CreaseDawfSolver *solver, gsize limit, guint8 region)
{
  g_autoptr (CreaseDawfSolver) fresh = crease_dawf_solver_new_full (f->labels, limit, NULL);

  g_assert_true (crease_dawf_solve (solver, f->sn, f->se, f->tn, f->lambda, f->y, NULL));
  g_assert_true (crease_dawf_solve (fresh, f->sn, f->se, f->tn, f->lambda, f->y_fresh, NULL));
  for (gsize i = 0; i < N; i++)
    if (region == 0 || f->labels->data[i] == region)
      g_assert_true (memcmp (&f->y[i], &f->y_fresh[i], sizeof (float)) == 0);
}

/* A re-solve on a solver set to factorise gives the factor's solution, to the bit, and
 * keeps the factor and the hierarchy: the next edit's build finds the edited component's
 * hierarchy near, solves it by multigrid, and the others by the factors taken over. */
static void
test_factorised_resolve (void)
{
  Fixture f;
  g_autoptr (CreaseDawfSolver) solver = NULL;
  CreaseDawfSolver *next;

  fixture_init (&f);
  solver = crease_dawf_solver_new_full (f.labels, ITERATIVE, NULL);
  solve_and_compare (&f, solver, ITERATIVE, 0);
  crease_dawf_solver_set_factorise (solver, TRUE);
  for (gsize i = 0; i < N; i++)
    f.lambda[i] *= 1.25f;
  compare_region (&f, solver, DIRECT, 0);
  g_assert_cmpint (crease_dawf_solver_reused (solver), ==, 0);
  for (int k = 0; k < solver->n_components; k++)
    g_assert_true (solver->components[k].factor != NULL && solver->components[k].mg != NULL);
  compare_region (&f, solver, DIRECT, 0);
  g_assert_cmpint (crease_dawf_solver_reused (solver), ==, 3);
  paint_disc (f.labels, 100, 70, 5, 0);
  next = crease_dawf_solver_new_from (f.labels, solver, TRUE, NULL);
  g_assert_nonnull (next);
  for (int k = 0; k < next->n_components; k++)
    g_assert_true ((next->components[k].factor == NULL) == (next->components[k].near != NULL));
  crease_dawf_solver_free (g_steal_pointer (&solver));
  solver = next;
  compare_region (&f, solver, ITERATIVE, 2);
  compare_region (&f, solver, DIRECT, 1);
  compare_region (&f, solver, DIRECT, 3);
  fixture_clear (&f);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_data_func ("/dawf-kept/direct/changed-inputs", &DIRECT, test_changed_inputs);
  g_test_add_data_func ("/dawf-kept/iterative/changed-inputs", &ITERATIVE,
                        test_changed_inputs);
  g_test_add_data_func ("/dawf-kept/direct/two-kept", &DIRECT, test_two_kept);
  g_test_add_data_func ("/dawf-kept/iterative/two-kept", &ITERATIVE, test_two_kept);
  g_test_add_func ("/dawf-kept/warm-not-kept-cold", test_warm_not_kept_cold);
  g_test_add_func ("/dawf-kept/kept-across-edit", test_kept_across_edit);
  g_test_add_func ("/dawf-kept/components-near", test_components_near);
  g_test_add_func ("/dawf-kept/hierarchy-near", test_hierarchy_near);
  g_test_add_func ("/dawf-kept/factorised-resolve", test_factorised_resolve);
  return g_test_run ();
}
