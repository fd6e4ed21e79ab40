/* SPDX-License-Identifier: GPL-3.0-or-later */
#include "config.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "crease-pipeline.h"
#include "probe-time.h"

/* Process CPU time so far, all threads. */
double
probe_cpu_ms (void)
{
  struct timespec ts;

  clock_gettime (CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

/* Minor page faults so far: fresh pages mapped (and zeroed) by the kernel. */
double
probe_faults (void)
{
  struct rusage u;

  getrusage (RUSAGE_SELF, &u);
  return (double) u.ru_minflt;
}

static int
cmpd (const void *a, const void *b)
{
  double x = *(const double *) a, y = *(const double *) b;

  return x < y ? -1 : x > y;
}

/* Sorts v in place. */
double
probe_median (double *v, int n)
{
  qsort (v, n, sizeof (double), cmpd);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static int
stage_index (ProbeStages *s, const char *name)
{
  for (int i = 0; i < s->n; i++)
    if (strcmp (s->names[i], name) == 0)
      return i;
  if (s->n == PROBE_MAX_STAGES)
    return -1;
  s->names[s->n] = g_intern_string (name);
  return s->n++;
}

void
probe_stages_add (ProbeStages *s, const GArray *timings, int move)
{
  g_assert_true (move >= 0 && move < PROBE_MAX_MOVES);
  for (guint i = 0; i < timings->len; i++)
    {
      const CreaseTiming *t = &g_array_index (timings, CreaseTiming, i);
      int k = stage_index (s, t->stage);

      if (k < 0)
        continue;
      if (s->last[k] != move + 1)
        {
          s->ms[k][s->counts[k]++] = 0;
          s->last[k] = move + 1;
        }
      s->ms[k][s->counts[k] - 1] += t->ms;
    }
}

void
probe_stages_print (ProbeStages *s)
{
  for (int k = 0; k < s->n; k++)
    printf ("  %s %.2f ms (%d runs)\n", s->names[k], probe_median (s->ms[k], s->counts[k]),
            s->counts[k]);
}
