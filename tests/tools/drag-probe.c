/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Times a landmark drag's previews as the editor runs them (DaWF alone, full size): 40
 * moves (CREASE_PROBE_MOVES) of landmark 48 of the source expression on a 4 px circle, 136 -> 002. Prints the
 * medians of wall and process CPU time per move and of each stage. */
#include "config.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "crease-pipeline.h"
#include "test-util.h"

#define MAX_MOVES 400
#define MAX_STAGES 24

static double
cpu_ms (void)
{
  struct timespec ts;

  clock_gettime (CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

static int
cmpd (const void *a, const void *b)
{
  double x = *(const double *) a, y = *(const double *) b;

  return x < y ? -1 : x > y;
}

static double
median (double *v, int n)
{
  qsort (v, n, sizeof (double), cmpd);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int
main (int argc, char **argv)
{
  g_autoptr (CreasePipeline) p = crease_pipeline_new ();
  CreaseInputs in;
  CreasePoint origin;
  static double wall[MAX_MOVES], cpu[MAX_MOVES], stage[MAX_STAGES][MAX_MOVES];
  int n_moves = g_getenv ("CREASE_PROBE_MOVES") ? CLAMP (atoi (g_getenv ("CREASE_PROBE_MOVES")), 1, MAX_MOVES) : 40;
  const char *names[MAX_STAGES];
  int n_stages = 0, counts[MAX_STAGES] = { 0 };
  g_autoptr (GError) error = NULL;

  test_load_pair ("136", "002", FALSE, &in);
  in.params.detail = CREASE_DETAIL_FOLDS;
  crease_result_free (crease_pipeline_run (p, &in, CREASE_METHOD_DAWF | CREASE_METHOD_WARP,
                                           CREASE_RUN_EXACT, NULL, &error));
  g_assert_no_error (error);
  origin = in.landmarks[CREASE_ROLE_SE]->points[48];
  for (int k = 0; k < n_moves; k++)
    {
      double angle = k * 2 * G_PI / 12, c0 = cpu_ms ();
      gint64 t0 = g_get_monotonic_time ();
      CreaseResult *r;

      in.landmarks[CREASE_ROLE_SE]->points[48]
        = (CreasePoint) { origin.x + 4 * cos (angle), origin.y + 4 * sin (angle) };
      r = crease_pipeline_run (p, &in, CREASE_METHOD_DAWF | CREASE_METHOD_WARP,
                               CREASE_RUN_PREVIEW, NULL, &error);
      g_assert_no_error (error);
      wall[k] = (g_get_monotonic_time () - t0) / 1e3;
      cpu[k] = cpu_ms () - c0;
      for (guint i = 0; i < r->timings->len; i++)
        {
          const CreaseTiming *t = &g_array_index (r->timings, CreaseTiming, i);
          int s = 0;

          while (s < n_stages && strcmp (names[s], t->stage) != 0)
            s++;
          if (s == n_stages && n_stages < MAX_STAGES)
            names[n_stages++] = g_intern_string (t->stage);
          if (s < MAX_STAGES)
            stage[s][counts[s]++] = t->ms;
        }
      crease_result_free (r);
    }
  printf ("drag-probe: %d moves, wall median %.1f ms, process CPU median %.1f ms\n", n_moves,
          median (wall, n_moves), median (cpu, n_moves));
  for (int s = 0; s < n_stages; s++)
    printf ("  %s %.2f ms (%d runs)\n", names[s], median (stage[s], counts[s]), counts[s]);
  crease_inputs_clear (&in);
  (void) argc;
  (void) argv;
  return 0;
}
