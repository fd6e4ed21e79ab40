/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Not a test: times the DaWF solver's build and solve (process CPU time, or wall time with
 * PROBE_WALL set), by multigrid (PROBE_FROM=0) then direct (PROBE_TO=2), on a region map
 * (a PNG) or on one disc of radius R ("disc:R"), the median of N runs (argv[2], 5).
 * The right-hand side is a fixed pseudo-random D_src, λ = 1. */
#include "config.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "crease-dawf-private.h"
#include "crease-image.h"
#include "crease-regions.h"

static double
now_ms (void)
{
  struct timespec ts;

  clock_gettime (g_getenv ("PROBE_WALL") ? CLOCK_MONOTONIC : CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

static CreaseLabels *
disc (int r)
{
  int size = 2 * r + 20;
  CreaseLabels *labels = crease_labels_new (size, size);

  for (int y = 0; y < size; y++)
    for (int x = 0; x < size; x++)
      if ((x - size / 2) * (x - size / 2) + (y - size / 2) * (y - size / 2) <= r * r)
        labels->data[y * size + x] = 1;
  return labels;
}

static int
env_int (const char *name, int fallback)
{
  return g_getenv (name) ? atoi (g_getenv (name)) : fallback;
}

int
main (int argc, char **argv)
{
  g_autoptr (GError) error = NULL;
  CreaseLabels *labels = g_str_has_prefix (argv[1], "disc:") ? disc (atoi (argv[1] + 5))
                                                              : crease_labels_load (argv[1], &error);
  gsize n = (gsize) labels->width * labels->height;
  float *sn = g_new0 (float, n), *se = g_new0 (float, n), *tn = g_new0 (float, n);
  float *lambda = g_new (float, n), *y = g_new (float, n);
  int reps = argc > 2 ? atoi (argv[2]) : 5;
  double build[64], solve[64];

  for (gsize i = 0; i < n; i++)
    {
      se[i] = (float) ((i * 7919) % 255) / 10.0f;
      lambda[i] = 1.0f;
    }
  reps = CLAMP (reps, 1, 64);
  for (int limit = env_int ("PROBE_FROM", 0); limit < env_int ("PROBE_TO", 2); limit++)
    {
      gsize unknowns = 0;

      for (int r = 0; r < reps; r++)
        {
          double t0 = now_ms (), t1;
          CreaseDawfSolver *s = crease_dawf_solver_new_full (labels, limit ? G_MAXSIZE : 0,
                                                             &error);

          t1 = now_ms ();
          crease_dawf_solve (s, sn, se, tn, lambda, y, &error);
          build[r] = t1 - t0;
          solve[r] = now_ms () - t1;
          unknowns = crease_dawf_solver_unknowns (s);
          crease_dawf_solver_free (s);
        }
      printf ("%s %zu unknowns: build %.2f solve %.2f ms\n", limit ? "direct" : "multigrid",
              unknowns, crease_percentile_of (build, reps, 50),
              crease_percentile_of (solve, reps, 50));
    }
  return 0;
}
