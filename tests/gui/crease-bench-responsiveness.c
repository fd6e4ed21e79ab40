/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The responsiveness benchmark: the editor on a real pair; drag a landmark, time each new
 * result until it is painted, and main-loop stalls. */
#include "config.h"

#include <glib/gi18n.h>
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "crease-application.h"
#include "crease-error.h"
#include "crease-regions.h"
#include "crease-window.h"

/* Usage: crease-bench-responsiveness (under a display; `meson test --benchmark` runs it
 * under Xvfb). It opens the 136 -> 002 pair from CREASE_FACES_DIR as `crease SN SE TN`
 * would, drives one drag of the source expression's landmark 48 through the landmark
 * tool's own drag path, prints the figures and quits.
 * CREASE_PREVIEW_REDUCTION=N: the window's "preview-reduction" (1: full-size previews).
 * CREASE_BENCH_VERBOSE: per move and per result timings. */

#define N_MOVES 40
#define MOVED_LANDMARK 48   /* the right mouth corner of the source expression */
#define STALL_MS 16.0

typedef enum { WAIT_FIRST, WAIT_MOVE, WAIT_PAINT, WAIT_FINAL, DONE } Phase;

typedef struct {
  CreaseWindow *window;
  Phase phase;
  int move;
  gint64 t0;
  GArray *latency;          /* double ms, one per move */
  GArray *worker_ms;        /* double ms, submit to texture ready */
  CreasePoint origin;
  double max_submit_ms;
  double max_handover_ms;   /* an upper bound: the loop iteration up to "result-shown" */
  gboolean measuring;
  double release_ms;        /* end of the drag to the exact result on screen */
  gboolean final_shown;
  int reduction;
} Bench;

static Bench bench;
static gint64 paint_start;
static double max_paint_ms;
static GArray *frames;      /* double ms, layout + paint of each frame while measuring */

/* Main-loop iterations: the time from leaving one poll to entering the next. */
static GPollFunc default_poll;
static gint64 poll_left;
static double max_iteration_ms;
static guint n_iterations, n_stalls;

static int
timed_poll (GPollFD *fds, guint nfds, int timeout)
{
  gint64 now = g_get_monotonic_time ();
  int ret;

  if (bench.measuring && poll_left > 0)
    {
      double ms = (now - poll_left) / 1000.0;

      n_iterations++;
      max_iteration_ms = MAX (max_iteration_ms, ms);
      if (ms > STALL_MS)
        n_stalls++;
    }
  ret = default_poll (fds, nfds, timeout);
  poll_left = g_get_monotonic_time ();
  return ret;
}

static double
percentile (GArray *values, double p)
{
  return crease_percentile_of ((const double *) values->data, values->len, p);
}

static void
finish (void)
{
  double median = percentile (bench.latency, 50);
  gboolean fast = median <= 60;
  gboolean smooth = bench.max_submit_ms <= STALL_MS && bench.max_handover_ms <= STALL_MS;

  bench.measuring = FALSE;
  printf ("bench-responsiveness: pair 136 -> 002 (1350x1350), %u landmark moves during one drag,\n"
          "  previews %s\n", bench.latency->len,
          bench.reduction > 0 ? "at a fixed reduction (CREASE_PREVIEW_REDUCTION)"
                              : "at the result view's resolution (CREASE_PREVIEW_REDUCTION=1: full size)");
  printf ("renderer: %s\n", G_OBJECT_TYPE_NAME (gtk_native_get_renderer (GTK_NATIVE (bench.window))));
  printf ("move to result on screen (ms): median %.1f, p90 %.1f, max %.1f\n", median,
          percentile (bench.latency, 90), percentile (bench.latency, 100));
  printf ("pipeline time per preview (ms): median %.1f\n", percentile (bench.worker_ms, 50));
  printf ("release to the exact full-size result on screen (ms): %.1f\n", bench.release_ms);
  printf ("main thread pipeline work (ms): submit max %.2f, result hand-over max %.2f "
          "(at most; the loop iteration that showed it)\n",
          bench.max_submit_ms, bench.max_handover_ms);
  printf ("main-loop iterations: %u, longest %.1f ms, %u over %.0f ms (any cause, painting included)\n",
          n_iterations, max_iteration_ms, n_stalls, STALL_MS);
  printf ("frames (layout + paint, ms): %u, median %.1f, p90 %.1f, longest %.1f\n", frames->len,
          percentile (frames, 50), percentile (frames, 90), max_paint_ms);
  printf ("median <= 60 ms: %s\n", fast ? "yes" : "NO");
  printf ("pipeline work blocked the main loop over 16 ms: %s\n", smooth ? "no" : "YES");
  fflush (stdout);
  bench.phase = DONE;
  g_application_quit (g_application_get_default ());
}

static void
next_move (void)
{
  CreaseLandmarkTool *tool = crease_window_get_landmark_tool (bench.window, CREASE_ROLE_SE);
  /* A small circle around the start, as a hand would move it. */
  double angle = bench.move * 2 * G_PI / 12;
  CreasePoint to = { bench.origin.x + 4 * cos (angle), bench.origin.y + 4 * sin (angle) };
  gint64 start;

  bench.t0 = g_get_monotonic_time ();
  start = bench.t0;
  crease_landmark_tool_move_to (tool, to);
  bench.max_submit_ms = MAX (bench.max_submit_ms, (g_get_monotonic_time () - start) / 1000.0);
  if (g_getenv ("CREASE_BENCH_VERBOSE"))
    printf ("  move %d: submit %.2f ms\n", bench.move, (g_get_monotonic_time () - start) / 1000.0);
  bench.phase = WAIT_MOVE;
}

static gboolean
next_move_idle (gpointer data)
{
  next_move ();
  return G_SOURCE_REMOVE;
}

/* The document as it stands is on screen: no request left unanswered. */
static gboolean
settled (CreaseWindow *window)
{
  gboolean busy;

  g_object_get (window, "busy", &busy, NULL);
  return !busy;
}

static void
on_result_shown (CreaseWindow *window, guint64 generation, CreaseResult *result, gpointer data)
{
  /* The reply's hand-over ran in this main-loop iteration, from when its poll returned. */
  if (bench.measuring && poll_left > 0)
    bench.max_handover_ms = MAX (bench.max_handover_ms,
                                 (g_get_monotonic_time () - poll_left) / 1000.0);
  if (bench.phase == WAIT_FIRST && settled (window))
    {
      const CreaseLandmarks *lm = crease_document_get_landmarks (crease_window_get_document (window),
                                                                 CREASE_ROLE_SE);
      bench.origin = lm->points[MOVED_LANDMARK];
      bench.measuring = TRUE;
      crease_landmark_tool_begin_move (crease_window_get_landmark_tool (window, CREASE_ROLE_SE),
                                       MOVED_LANDMARK);
      next_move ();
    }
  else if (bench.phase == WAIT_MOVE && settled (window))
    bench.phase = WAIT_PAINT;
  else if (bench.phase == WAIT_FINAL && settled (window))
    bench.final_shown = TRUE;
}

static void
on_after_paint (GdkFrameClock *clock, gpointer data)
{
  double ms;

  if (bench.phase == WAIT_FINAL && bench.final_shown)
    {
      bench.release_ms = (g_get_monotonic_time () - bench.t0) / 1000.0;
      finish ();
      return;
    }
  if (bench.phase != WAIT_PAINT)
    return;
  ms = (g_get_monotonic_time () - bench.t0) / 1000.0;
  g_array_append_val (bench.latency, ms);
  if (++bench.move < N_MOVES)
    {
      /* Let the frame finish before the next move, as between two motion events. */
      bench.phase = WAIT_MOVE;
      g_idle_add_full (G_PRIORITY_DEFAULT, next_move_idle, NULL, NULL);
      return;
    }
  bench.phase = WAIT_FINAL;
  bench.t0 = g_get_monotonic_time ();
  crease_landmark_tool_end_move (crease_window_get_landmark_tool (bench.window, CREASE_ROLE_SE));
}

static void
on_before_paint (GdkFrameClock *clock, gpointer data)
{
  paint_start = g_get_monotonic_time ();
}

static void
on_paint_done (GdkFrameClock *clock, gpointer data)
{
  if (bench.measuring && paint_start > 0)
    {
      double ms = (g_get_monotonic_time () - paint_start) / 1000.0;

      max_paint_ms = MAX (max_paint_ms, ms);
      g_array_append_val (frames, ms);
    }
}

static void
on_map (GtkWidget *widget, gpointer data)
{
  GdkFrameClock *clock = gtk_widget_get_frame_clock (widget);

  g_signal_connect (clock, "before-paint", G_CALLBACK (on_before_paint), NULL);
  g_signal_connect (clock, "after-paint", G_CALLBACK (on_paint_done), NULL);
  g_signal_connect (clock, "after-paint", G_CALLBACK (on_after_paint), NULL);
}

static void
on_worker_reply_ms (CreaseWindow *window, guint64 generation, CreaseResult *result, gpointer data)
{
  if (bench.measuring)
    {
      double ms = crease_result_total_ms (result);
      g_array_append_val (bench.worker_ms, ms);
      if (g_getenv ("CREASE_BENCH_VERBOSE"))
        {
          GString *s = g_string_new (NULL);

          for (guint i = 0; i < result->timings->len; i++)
            {
              const CreaseTiming *t = &g_array_index (result->timings, CreaseTiming, i);
              g_string_append_printf (s, " %s=%.1f", t->stage, t->ms);
            }
          printf ("  result %" G_GUINT64_FORMAT ":%s\n", generation, s->str);
          g_string_free (s, TRUE);
        }
    }
}

static gboolean
watchdog (gpointer data)
{
  fprintf (stderr, "bench-responsiveness: no progress for 180 s (phase %d, move %d): %s\n",
           bench.phase, bench.move, bench.window ? crease_window_get_message (bench.window) : "no window");
  exit (1);
}

static void
on_window_added (GtkApplication *app, GtkWindow *window, gpointer data)
{
  if (!CREASE_IS_WINDOW (window) || bench.window != NULL)
    return;
  bench.window = CREASE_WINDOW (window);
  if (bench.reduction > 0)
    g_object_set (window, "preview-reduction", bench.reduction, NULL);
  g_signal_connect (window, "result-shown", G_CALLBACK (on_result_shown), NULL);
  g_signal_connect (window, "result-shown", G_CALLBACK (on_worker_reply_ms), NULL);
  g_signal_connect (window, "map", G_CALLBACK (on_map), NULL);
}

int
main (int argc, char **argv)
{
  g_autoptr (CreaseApplication) app = NULL;
  const char *dir = g_getenv ("CREASE_FACES_DIR") ? g_getenv ("CREASE_FACES_DIR")
                                                  : "tests/data/faces";
  const char *files[3] = { "neutral/136.jpg", "smiling/136.jpg", "neutral/002.jpg" };
  g_autoptr (GPtrArray) args = g_ptr_array_new_with_free_func (g_free);
  int status;

  setlocale (LC_ALL, "");
  bindtextdomain (GETTEXT_PACKAGE, LOCALEDIR);
  bind_textdomain_codeset (GETTEXT_PACKAGE, "UTF-8");
  textdomain (GETTEXT_PACKAGE);

  /* The photos as `crease SN SE TN` opens them, with the .pts and labels beside. */
  g_ptr_array_add (args, g_strdup (argc > 0 ? argv[0] : "crease-bench-responsiveness"));
  for (int r = 0; r < 3; r++)
    {
      char *path = g_build_filename (dir, files[r], NULL);

      if (!g_file_test (path, G_FILE_TEST_IS_REGULAR))
        {
          fprintf (stderr, "bench-responsiveness: %s is missing (set CREASE_FACES_DIR)\n", path);
          return 1;
        }
      g_ptr_array_add (args, path);
    }
  g_ptr_array_add (args, NULL);

  bench = (Bench) { .phase = WAIT_FIRST };
  if (g_getenv ("CREASE_PREVIEW_REDUCTION"))
    bench.reduction = CLAMP (atoi (g_getenv ("CREASE_PREVIEW_REDUCTION")), 1, 8);
  bench.latency = g_array_new (FALSE, FALSE, sizeof (double));
  bench.worker_ms = g_array_new (FALSE, FALSE, sizeof (double));
  frames = g_array_new (FALSE, FALSE, sizeof (double));
  default_poll = g_main_context_get_poll_func (NULL);
  g_main_context_set_poll_func (NULL, timed_poll);
  g_timeout_add_seconds (180, watchdog, NULL);

  app = crease_application_new ();
  /* This process alone: never a window in an editor already running. */
  g_application_set_flags (G_APPLICATION (app),
                           g_application_get_flags (G_APPLICATION (app)) | G_APPLICATION_NON_UNIQUE);
  g_signal_connect (app, "window-added", G_CALLBACK (on_window_added), NULL);
  status = g_application_run (G_APPLICATION (app), (int) args->len - 1, (char **) args->pdata);
  return bench.phase == DONE ? status : 1;
}
