/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The live benchmark's report: the figures of every action, and the cold synth run by
 * `crease-cli bench` beside them. */
#include "config.h"

#include <math.h>
#include <stdio.h>

#include <json-glib/json-glib.h>

#include "crease-bench-responsiveness.h"
#include "crease-regions.h"

static double
percentile (GArray *values, double p)
{
  if (values->len == 0)
    return NAN;
  return crease_percentile_of ((const double *) values->data, values->len, p);
}

/* The cold full synth, bench case (c), in a child as `crease-cli bench` runs it. */
static double
cold_synth_ms (void)
{
  const char *cli = g_getenv ("CREASE_CLI");
  const char *faces = g_getenv ("CREASE_FACES_DIR") ? g_getenv ("CREASE_FACES_DIR")
                                                    : "tests/data/faces";
  const char *argv[] = { cli, "bench", "--case", "c", "--faces", faces, "--repeat", "3", NULL };
  g_autofree char *out = NULL;
  g_autoptr (GError) error = NULL;
  g_autoptr (JsonParser) parser = json_parser_new ();
  int status = 0;

  if (cli == NULL)
    return NAN;
  if (!g_spawn_sync (NULL, (char **) argv, NULL, G_SPAWN_STDERR_TO_DEV_NULL, NULL, NULL, &out,
                     NULL, &status, &error)
      || !g_spawn_check_wait_status (status, &error) || !json_parser_load_from_data (parser, out, -1, &error))
    {
      fprintf (stderr, "bench-responsiveness: cold synth: %s\n", error->message);
      return NAN;
    }
  return json_object_get_double_member (json_node_get_object (json_parser_get_root (parser)),
                                        "dawf_ms");
}

/* The first edit's, after the pause before it (PAUSE_BEFORE_MS). */
static double
first_of (GArray *values)
{
  return values->len > 0 ? g_array_index (values, double, 0) : NAN;
}

static void
print_flips (Figures *x, int w, int h)
{
  g_autoptr (GString) firsts = g_string_new (NULL);

  for (guint i = 0; i < x->first_flip_ms->len; i++)
    g_string_append_printf (firsts, " %.1f", g_array_index (x->first_flip_ms, double, i));
  printf ("live flip %dx%d: first flip after release %.1f ms, later flips median %.1f ms\n",
          w, h, percentile (x->first_flip_ms, 50), percentile (x->later_flip_ms, 50));
  printf ("  (flip %dx%d: the first flip of each of %u releases, %d ms after its last result:%s ms; "
          "later flips max %.1f ms; resident %.0f MB at the start, peak %.0f MB)\n", w, h,
          x->first_flip_ms->len, FLIP_DELAY_MS, firsts->str, percentile (x->later_flip_ms, 100),
          x->resident_mb, x->peak_mb);
}

void
bench_print_figures (void)
{
  char load[64] = "?";
  g_autofree char *uptime = NULL;

  if (g_file_get_contents ("/proc/loadavg", &uptime, NULL, NULL))
    sscanf (uptime, "%63[^ ]", load);
  printf ("bench-responsiveness: 136 -> 002, %d edits per action, previews %s; "
          "load average %s at the end\n", N_EDITS,
          bench.reduction > 0 ? "at a fixed reduction (CREASE_PREVIEW_REDUCTION)"
                              : "as the editor chooses them", load);
  for (int f = 0; f < 2; f++)
    for (int a = 0; a < N_ACTIONS; a++)
      {
        Figures *x = &bench.fig[f][a];
        int w = f ? FRAME_W : 1350, h = f ? FRAME_H : 1350;

        if (x->skipped)
          continue;
        if (a == ACT_FLIP)
          {
            print_flips (x, w, h);
            continue;
          }
        if (a >= N_LIVE)
          {
            printf ("live %s %dx%d: main-loop stall max %.1f ms, %u iterations over %.0f ms, "
                    "on disk after %.1f ms\n", action_names[a], w, h, x->longest_iteration,
                    x->stalls, STALL_MS, x->written_ms);
            printf ("  (%s %dx%d: without a frame painted: stall max %.1f ms, %u over %.0f ms; "
                    "resident %.0f MB at the start, peak %.0f MB)\n", action_names[a], w, h,
                    x->longest_unpainted, x->stalls_unpainted, STALL_MS, x->resident_mb,
                    x->peak_mb);
            continue;
          }
        printf ("live %s %dx%d: worker median %.1f ms p90 %.1f ms, on screen median %.1f ms, "
                "hand-over max %.1f ms, exact after release %.1f ms\n", action_names[a], w, h,
                percentile (x->worker_ms, 50), percentile (x->worker_ms, 90),
                percentile (x->screen_ms, 50), x->handover_max, x->release_ms);
        printf ("  (%s %dx%d: %u results; the first on screen %.1f ms, worker %.1f ms; "
                "edit call max %.1f ms; main-loop stall max %.1f ms, "
                "%u iterations over %.0f ms, any cause; without a frame painted %.1f ms, %u; "
                "hand-over cpu max %.1f ms; the side panel's figures max %.1f ms, cpu %.1f ms; "
                "every method exact after release %.1f ms)\n",
                action_names[a], w, h, x->worker_ms->len, first_of (x->screen_ms),
                first_of (x->worker_ms), x->submit_max, x->longest_iteration,
                x->stalls, STALL_MS, x->longest_unpainted, x->stalls_unpainted,
                x->handover_cpu_max, x->figures_max, x->figures_cpu_max, x->complete_ms);
      }
  printf ("live baseline: cold synth %.1f ms\n", cold_synth_ms ());
  fflush (stdout);
}
