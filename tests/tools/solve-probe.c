/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Times the DaWF solver's build and solve on a region map, direct and by multigrid. */
#include "config.h"

#include <stdio.h>
#include <stdlib.h>

#include "crease-dawf-private.h"
#include "crease-image.h"

#include <time.h>

static double
now_ms (void)
{
  struct timespec ts;

  clock_gettime (g_getenv ("PROBE_WALL") ? CLOCK_MONOTONIC : CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

int
main (int argc, char **argv)
{
  g_autoptr (GError) error = NULL;
  CreaseLabels *labels = crease_labels_load (argv[1], &error);
  gsize n = (gsize) labels->width * labels->height;
  float *sn = g_new0 (float, n), *se = g_new0 (float, n), *tn = g_new0 (float, n);
  float *lambda = g_new (float, n), *y = g_new (float, n);
  int reps = argc > 2 ? atoi (argv[2]) : 5;

  for (gsize i = 0; i < n; i++)
    {
      se[i] = (float) ((i * 7919) % 255) / 10.0f;
      lambda[i] = 1.0f;
    }
  for (int limit = atoi (g_getenv ("PROBE_FROM") ? g_getenv ("PROBE_FROM") : "0"); limit < (g_getenv ("PROBE_TO") ? atoi (g_getenv ("PROBE_TO")) : 2); limit++)
    for (int r = 0; r < reps; r++)
      {
        double t0 = now_ms (), t1, t2;
        CreaseDawfSolver *s = crease_dawf_solver_new_full (labels, limit ? G_MAXSIZE : 0, &error);
        t1 = now_ms ();
        crease_dawf_solve (s, sn, se, tn, lambda, y, &error);
        t2 = now_ms ();
        printf ("%s build %.2f solve %.2f\n", limit ? "direct" : "multigrid", t1 - t0, t2 - t1);
        crease_dawf_solver_free (s);
      }
  return 0;
}
