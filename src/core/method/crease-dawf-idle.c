/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §5: the factors a re-solve would make, made while the editor is idle,
 * on a thread of their own. */
#include "config.h"

#include "crease-dawf-internal.h"
#include "crease-dawf-private.h"

enum { IDLE_WAITING, IDLE_RUNNING, IDLE_DONE, IDLE_DROPPED };

/* Shared by the component and the thread, each holding a reference. Only the thread
 * writes @factor, before it sets @state to IDLE_DONE; then the component takes it. */
struct _CreaseDawfIdle {
  gint refs;                /* atomic */
  gint state;               /* atomic */
  int n, width, height;
  int *pixels;              /* a copy of the component's: the thread's alone */
  cholmod_factor *factor;
};

typedef struct {
  CreaseDawfIdle **idles;
  int n;
  GCancellable *cancellable;
  CreaseDawfIdleHook hook;
  gpointer hook_data;
} IdleRun;

static CreaseDawfIdleHook idle_hook;
static gpointer idle_hook_data;

void
crease_dawf_set_idle_hook (CreaseDawfIdleHook hook, gpointer data)
{
  idle_hook = hook;
  idle_hook_data = data;
}

CreaseDawfIdle *
crease_dawf_idle_new (const int *pixels, int n, int width, int height)
{
  CreaseDawfIdle *idle = g_new0 (CreaseDawfIdle, 1);

  idle->refs = 1;
  idle->state = IDLE_WAITING;
  idle->n = n;
  idle->width = width;
  idle->height = height;
  idle->pixels = g_memdup2 (pixels, sizeof (int) * n);
  return idle;
}

static void
idle_unref (CreaseDawfIdle *idle, cholmod_common *common)
{
  if (!g_atomic_int_dec_and_test (&idle->refs))
    return;
  if (idle->factor != NULL)
    cholmod_free_factor (&idle->factor, common);
  g_free (idle->pixels);
  g_free (idle);
}

void
crease_dawf_idle_clear (CreaseDawfIdle **idle, cholmod_common *common)
{
  if (*idle == NULL)
    return;
  g_atomic_int_compare_and_exchange (&(*idle)->state, IDLE_WAITING, IDLE_DROPPED);
  idle_unref (g_steal_pointer (idle), common);
}

cholmod_factor *
crease_dawf_idle_take (CreaseDawfIdle **idle, cholmod_common *common)
{
  int state = g_atomic_int_get (&(*idle)->state);
  cholmod_factor *factor;

  if (state != IDLE_DONE && state != IDLE_DROPPED)
    return NULL;
  factor = g_steal_pointer (&(*idle)->factor);
  idle_unref (g_steal_pointer (idle), common);
  return factor;
}

gboolean
crease_dawf_idle_drop (CreaseDawfIdle **idle, cholmod_common *common)
{
  g_atomic_int_compare_and_exchange (&(*idle)->state, IDLE_WAITING, IDLE_DROPPED);
  if (g_atomic_int_get (&(*idle)->state) != IDLE_DROPPED)
    return FALSE;
  idle_unref (g_steal_pointer (idle), common);
  return TRUE;
}

static gpointer
idle_thread (gpointer data)
{
  IdleRun *run = data;
  cholmod_common common;

  crease_dawf_setup_common (&common);
  for (int k = 0; k < run->n; k++)
    {
      CreaseDawfIdle *idle = run->idles[k];

      /* Stopped between components: one started runs to its end. */
      if (!g_cancellable_is_cancelled (run->cancellable)
          && g_atomic_int_compare_and_exchange (&idle->state, IDLE_WAITING, IDLE_RUNNING))
        {
          if (run->hook != NULL)
            run->hook (k, run->n, run->hook_data);
          idle->factor = crease_dawf_factorise_pixels (idle->pixels, idle->n, idle->width,
                                                       idle->height, &common);
          g_atomic_int_set (&idle->state, idle->factor != NULL ? IDLE_DONE : IDLE_DROPPED);
        }
      else
        g_atomic_int_compare_and_exchange (&idle->state, IDLE_WAITING, IDLE_DROPPED);
      idle_unref (idle, &common);
    }
  if (run->hook != NULL)
    run->hook (run->n, run->n, run->hook_data);
  cholmod_finish (&common);
  g_clear_object (&run->cancellable);
  g_free (run->idles);
  g_free (run);
  return NULL;
}

void
crease_dawf_idle_start (CreaseDawfIdle *const *idles, int n, GCancellable *cancellable)
{
  IdleRun *run = g_new0 (IdleRun, 1);

  run->idles = g_new (CreaseDawfIdle *, n);
  for (int k = 0; k < n; k++)
    {
      g_atomic_int_inc (&idles[k]->refs);
      run->idles[k] = idles[k];
    }
  run->n = n;
  run->cancellable = cancellable != NULL ? g_object_ref (cancellable) : NULL;
  run->hook = idle_hook;
  run->hook_data = idle_hook_data;
  /* The thread keeps the nice of the caller's (the worker's 10): above it, it would take
   * the CPU from a run that comes while a component is in the making; under load it
   * starves, and the runs do without its factors. */
  g_thread_unref (g_thread_new ("crease-factorise", idle_thread, run));
}
