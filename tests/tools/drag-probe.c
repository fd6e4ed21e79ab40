/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Times a landmark drag's previews as the editor runs them (DaWF alone, full size): 40
 * moves (CREASE_PROBE_MOVES) of landmark 48 of the source expression on a 4 px circle, 136 -> 002
 * (CREASE_PROBE_PAIR=SOURCE:TARGET another pair of tests/data, e.g. 030:002, whose mouth opens). Prints the
 * medians of wall and process CPU time per move and of each stage. A stage's figure for a
 * move is the sum of all the move timed under its name: a run that measures the ranges
 * beside the regions stage adds their time to "regions" (crease_result_add_timing()), CPU
 * of two jobs that may have run side by side, not the stage's wall time. CREASE_PROBE_SUM=1
 * also prints a checksum of every move's outputs, to compare two builds' bytes. */
#include "config.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "crease-pipeline.h"
#include "crease-warp.h"
#include "probe-time.h"
#include "test-util.h"

static guint64
sum_bytes (guint64 h, const void *data, gsize n)
{
  const guint8 *b = data;

  for (gsize i = 0; i < n; i++)
    h = (h ^ b[i]) * 1099511628211ull;
  return h;
}

static guint64
sum_image (guint64 h, const CreaseImage *image)
{
  if (image == NULL)
    return sum_bytes (h, "-", 1);
  for (int c = 0; c < image->channels; c++)
    h = sum_bytes (h, crease_image_plane (image, c), (gsize) image->width * image->height * sizeof (float));
  return h;
}

/* What a preview shows and reports: its planes, CorD, the λ used, the lip line and the
 * ranges. */
static guint64
sum_result (guint64 h, const CreaseResult *r)
{
  h = sum_image (h, r->warp);
  h = sum_image (h, r->dawf);
  h = sum_image (h, r->d_src);
  h = sum_image (h, r->d_syn_dawf);
  h = sum_bytes (h, &r->cord_dawf, sizeof r->cord_dawf);
  h = sum_bytes (h, &r->cord_mapped_dawf, sizeof r->cord_mapped_dawf);
  h = sum_bytes (h, &r->lip_line.kink_deg, sizeof r->lip_line.kink_deg);
  h = sum_bytes (h, &r->lip_line.kink_near, sizeof r->lip_line.kink_near);
  h = sum_bytes (h, &r->lip_line.turn_deg, sizeof r->lip_line.turn_deg);
  h = sum_bytes (h, r->range.lo, sizeof r->range.lo);
  h = sum_bytes (h, r->range.hi, sizeof r->range.hi);
  return sum_bytes (h, r->lambda, sizeof r->lambda);
}

/* CREASE_PROBE_WARP: one warp of a 1-channel 1200² plane through a rotation onto a 1040²
 * grid, 40 times, CPU time per warp (CREASE_FOLDS_LANES=4: the scalar loop). */
static void
probe_warp (void)
{
  g_autoptr (CreaseImage) src = crease_image_new (1200, 1200, 1);
  g_autoptr (CreaseImage) out = crease_image_new (1040, 1040, 1);
  CreaseWarpMap *map = crease_warp_map_alloc (1040, 1040);
  double t[40];

  for (gsize i = 0; i < 1200 * 1200; i++)
    crease_image_plane (src, 0)[i] = (float) (i % 977);
  for (int y = 0; y < 1040; y++)
    for (int x = 0; x < 1040; x++)
      {
        map->sx[y * 1040 + x] = (float) (60 + 0.98 * x + 0.05 * y);
        map->sy[y * 1040 + x] = (float) (40 - 0.05 * x + 0.98 * y);
      }
  for (int k = 0; k < 40; k++)
    {
      double c0 = probe_cpu_ms ();

      crease_warp_image_into (src, map, out);
      t[k] = probe_cpu_ms () - c0;
    }
  printf ("warp: CPU median %.2f ms\n", probe_median (t, 40));
  crease_warp_map_free (map);
}

int
main (int argc, char **argv)
{
  g_autoptr (CreasePipeline) p = crease_pipeline_new ();
  CreaseInputs in;
  CreasePoint origin;
  static double wall[PROBE_MAX_MOVES], cpu[PROBE_MAX_MOVES], flt[PROBE_MAX_MOVES];
  static ProbeStages stages;
  int n_moves = g_getenv ("CREASE_PROBE_MOVES") ? CLAMP (atoi (g_getenv ("CREASE_PROBE_MOVES")), 1, PROBE_MAX_MOVES) : 40;
  int grid_w = 0, grid_h = 0;
  g_autoptr (GError) error = NULL;
  gboolean sum = g_getenv ("CREASE_PROBE_SUM") != NULL;
  guint64 all = 14695981039346656037ull;

  if (g_getenv ("CREASE_PROBE_WARP"))
    {
      probe_warp ();
      return 0;
    }
  g_auto (GStrv) pair = g_strsplit (g_getenv ("CREASE_PROBE_PAIR") ? g_getenv ("CREASE_PROBE_PAIR")
                                                                 : "136:002", ":", 2);

  g_assert_true (pair[0] != NULL && pair[1] != NULL);
  test_load_pair (pair[0], pair[1], g_getenv ("CREASE_PROBE_COMPACT") != NULL, &in);
  in.params.detail = CREASE_DETAIL_FOLDS;
  crease_result_free (crease_pipeline_run (p, &in, CREASE_METHOD_DAWF | CREASE_METHOD_WARP,
                                           CREASE_RUN_EXACT, NULL, &error));
  g_assert_no_error (error);
  origin = in.landmarks[CREASE_ROLE_SE]->points[48];
  for (int k = 0; k < n_moves; k++)
    {
      double angle = k * 2 * G_PI / 12, c0 = probe_cpu_ms (), f0 = probe_faults ();
      gint64 t0 = g_get_monotonic_time ();
      CreaseResult *r;

      in.landmarks[CREASE_ROLE_SE]->points[48]
        = (CreasePoint) { origin.x + 4 * cos (angle), origin.y + 4 * sin (angle) };
      r = crease_pipeline_run (p, &in, CREASE_METHOD_DAWF | CREASE_METHOD_WARP,
                               CREASE_RUN_PREVIEW, NULL, &error);
      g_assert_no_error (error);
      wall[k] = (g_get_monotonic_time () - t0) / 1e3;
      grid_w = r->width;
      grid_h = r->height;
      cpu[k] = probe_cpu_ms () - c0;
      flt[k] = probe_faults () - f0;
      probe_stages_add (&stages, r->timings, k);
      if (sum)
        {
          guint64 h = sum_result (14695981039346656037ull, r);

          printf ("move %d: %016" G_GINT64_MODIFIER "x\n", k, h);
          all = sum_bytes (all, &h, sizeof h);
        }
      crease_result_free (r);
    }
  if (sum)
    printf ("all moves: %016" G_GINT64_MODIFIER "x\n", all);
  printf ("drag-probe: %d moves on a %d x %d grid, wall median %.1f ms, process CPU median "
          "%.1f ms, page faults median %.0f\n", n_moves, grid_w, grid_h, probe_median (wall, n_moves),
          probe_median (cpu, n_moves), probe_median (flt, n_moves));
  probe_stages_print (&stages);
  crease_inputs_clear (&in);
  (void) argc;
  (void) argv;
  return 0;
}
