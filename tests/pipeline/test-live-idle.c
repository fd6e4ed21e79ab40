/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The factorisation a live pipeline makes while the editor is idle
 * (crease_pipeline_factorise_idle): taken by the next re-solve, cancelled in the making,
 * and started again after a cancelled one; each result against a cold run's. */
#include "config.h"

#include "crease-dawf-private.h"
#include "crease-pipeline.h"
#include "crease-pipeline-private.h"
#include "crease-tsan.h"
#include "test-live.h"
#include "test-util.h"

/* The factorisation made while idle (crease_pipeline_factorise_idle), its components
 * held in the making by the hook until the test releases them. The hook gives up after
 * a minute, so that a run that waited for it fails an assertion instead of hanging. */
typedef struct {
  GMutex lock;
  GCond cond;
  int started;              /* components the idle work started */
  gboolean inside, released, ended, gave_up;
} IdleHold;

static void
hold_idle (int k, int n, gpointer data)
{
  IdleHold *h = data;
  gint64 end = g_get_monotonic_time () + 60 * G_TIME_SPAN_SECOND;

  crease_mutex_lock (&h->lock);
  h->started += k < n;
  h->inside = k < n;
  h->ended = k == n;
  g_cond_broadcast (&h->cond);
  while (k < n && !h->released && !h->gave_up)
    h->gave_up = !crease_cond_wait_until (&h->cond, &h->lock, end);
  h->inside = FALSE;
  crease_mutex_unlock (&h->lock);
}

static void
wait_for (IdleHold *h, const gboolean *what)
{
  crease_mutex_lock (&h->lock);
  while (!*what)
    crease_cond_wait (&h->cond, &h->lock);
  crease_mutex_unlock (&h->lock);
}

/* Whether *@what came within @seconds. */
static gboolean
wait_until (IdleHold *h, const gboolean *what, int seconds)
{
  gint64 end = g_get_monotonic_time () + seconds * G_TIME_SPAN_SECOND;
  gboolean came;

  crease_mutex_lock (&h->lock);
  while (!*what && crease_cond_wait_until (&h->cond, &h->lock, end))
    ;
  came = *what;
  crease_mutex_unlock (&h->lock);
  return came;
}

static void
release_idle (IdleHold *h)
{
  crease_mutex_lock (&h->lock);
  h->released = TRUE;
  g_cond_broadcast (&h->cond);
  crease_mutex_unlock (&h->lock);
  wait_for (h, &h->ended);
}

/* After an exact run, the idle work factorises the components a re-solve needs, on its
 * own thread: a d0 change's preview arriving while it holds the first component is
 * answered meanwhile (that one by multigrid, the others factorised by the run itself),
 * the next run takes the factor made, and the result equals a cold run. */
static void
test_idle_factorise (void)
{
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  IdleHold h = { 0 };
  CreaseInputs in;
  int components;

  test_load_pair ("136", "002", FALSE, &in);
  crease_result_free (run_flags (live, &in, CREASE_RUN_EXACT));
  components = crease_dawf_solver_components (live->solver);
  g_assert_cmpint (crease_dawf_solver_factors (live->solver), ==, 0);
  crease_dawf_set_idle_hook (hold_idle, &h);
  crease_pipeline_factorise_idle (live, NULL);
  crease_dawf_set_idle_hook (NULL, NULL);
  wait_for (&h, &h.inside);
  in.params.d0 += 1;
  crease_result_free (run_flags (live, &in, CREASE_RUN_PREVIEW));
  crease_mutex_lock (&h.lock);
  g_assert_false (h.gave_up);
  g_assert_true (h.inside);
  crease_mutex_unlock (&h.lock);
  g_assert_cmpint (crease_dawf_solver_factors (live->solver), ==, components - 1);
  release_idle (&h);
  g_assert_cmpint (h.started, ==, 1);
  in.params.d0 += 1;
  crease_result_free (run_flags (live, &in, CREASE_RUN_PREVIEW));
  g_assert_cmpint (crease_dawf_solver_factors (live->solver), ==, components);
  compare_with_cold (live, &in);
  crease_inputs_clear (&in);
}

/* Cancelled while it makes its first component, the idle work starts no other; the
 * factor it made is taken by the next solve, and the result equals a cold run. */
static void
test_idle_factorise_cancelled (void)
{
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  g_autoptr (GCancellable) cancellable = g_cancellable_new ();
  IdleHold h = { 0 };
  CreaseInputs in;

  test_load_pair ("136", "002", FALSE, &in);
  crease_result_free (run_flags (live, &in, CREASE_RUN_EXACT));
  g_assert_cmpint (crease_dawf_solver_components (live->solver), >, 1);
  crease_dawf_set_idle_hook (hold_idle, &h);
  crease_pipeline_factorise_idle (live, cancellable);
  crease_dawf_set_idle_hook (NULL, NULL);
  wait_for (&h, &h.inside);
  g_cancellable_cancel (cancellable);
  release_idle (&h);
  g_assert_cmpint (h.started, ==, 1);
  g_assert_false (h.gave_up);
  in.params.d0 += 1;
  compare_with_cold (live, &in);
  g_assert_cmpint (crease_dawf_solver_factors (live->solver), ==,
                   crease_dawf_solver_components (live->solver));
  crease_inputs_clear (&in);
}

/* The next idle work after a cancelled one, with no solve between (a run that reuses its
 * kept solutions leaves them so): it takes the factor made and makes those the cancelled
 * one dropped, rather than leave them to the first re-solve. */
static void
test_idle_factorise_again (void)
{
  g_autoptr (CreasePipeline) live = crease_pipeline_new ();
  g_autoptr (GCancellable) cancellable = g_cancellable_new ();
  IdleHold h = { 0 };
  CreaseInputs in;
  int components;
  gboolean ended;

  test_load_pair ("136", "002", FALSE, &in);
  crease_result_free (run_flags (live, &in, CREASE_RUN_EXACT));
  components = crease_dawf_solver_components (live->solver);
  crease_dawf_set_idle_hook (hold_idle, &h);
  crease_pipeline_factorise_idle (live, cancellable);
  wait_for (&h, &h.inside);
  g_cancellable_cancel (cancellable);
  release_idle (&h);
  crease_mutex_lock (&h.lock);
  h.started = 0;
  h.ended = FALSE;
  crease_mutex_unlock (&h.lock);
  crease_pipeline_factorise_idle (live, NULL);
  crease_dawf_set_idle_hook (NULL, NULL);
  ended = wait_until (&h, &h.ended, 20);
  g_assert_true (ended);
  g_assert_cmpint (h.started, ==, components - 1);
  g_assert_cmpint (crease_dawf_solver_factors (live->solver), ==, 1);
  in.params.d0 += 1;
  compare_with_cold (live, &in);
  g_assert_cmpint (crease_dawf_solver_factors (live->solver), ==, components);
  crease_inputs_clear (&in);
}

void
live_add_idle_tests (void)
{
  g_test_add_func ("/live/idle-factorise", test_idle_factorise);
  g_test_add_func ("/live/idle-factorise-cancelled", test_idle_factorise_cancelled);
  g_test_add_func ("/live/idle-factorise-again", test_idle_factorise_again);
}
