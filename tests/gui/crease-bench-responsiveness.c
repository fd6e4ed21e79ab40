/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The live benchmark: the editor on a real pair, at its size and padded into a 4000×3000
 * frame; a landmark drag, a brush stroke, an eraser stroke and d0 changes, each edit timed
 * on the worker and until it is painted, the hand-over and the exact result after release. */
#include "config.h"

#include <glib/gi18n.h>
#include <glib/gstdio.h>
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "crease-application.h"
#include "crease-bench-frames.h"
#include "crease-bench-responsiveness.h"
#include "crease-error.h"
#include "crease-regions.h"
#include "crease-window.h"
#include "crease-window-project.h"

/* Usage: crease-bench-responsiveness (under a display; `meson test --benchmark` runs it
 * under Xvfb). It opens the 136 -> 002 pair from CREASE_FACES_DIR as `crease SN SE TN`
 * would, drives each action through the paths the tools take, then the same pair padded
 * into a 4000×3000 frame, and prints one line per action and frame:
 *   live <action> <W>x<H>: worker median X ms p90 Y ms, on screen median Z ms,
 *   hand-over max W ms, exact after release V ms
 * and `live baseline: cold synth X ms`, bench case (c) run by CREASE_CLI in the same run.
 * "Hand-over" is the whole main-loop iteration that took a reply answering a request,
 * from its poll's return to the next poll (an upper bound: it counts whatever was
 * dispatched with it); the line after gives its CPU time, which a core taken by another
 * process does not inflate, and the longest iteration that put a result's figures in the
 * side panel (they follow its first frame, "figures-pending").
 * "Exact after release" is the first frame painted after the release's first exact result
 * (what the result view shows); the line after it gives the time until every method's
 * exact result was shown and the editor was idle, and the first edit's figures: each
 * action starts PAUSE_BEFORE_MS after the exact result before it.
 * After the four actions of each frame it autosaves (a region renamed, the interval set to
 * 1 s) and saves the project, and prints for each
 *   live <autosave|save> <W>x<H>: main-loop stall max X ms, N iterations over 16 ms,
 *   on disk after Y ms
 * "main-loop stall max" is the longest main-loop iteration while the action ran, of any
 * cause, then of those that painted no frame (a stall that is not GTK drawing the
 * window); autosave's "on disk after" includes up to 1 s of its timer.
 * Then it exports the result (JPEG), the comparison sheet (PDF, as the chooser proposes)
 * and the sheet as PNG, printing the same line for each, and the editor's resident memory
 * at its start and its peak while it ran (the peak reset at the start).
 * After d0, the flip action prints
 *   live flip <W>x<H>: first flip after release X ms, later flips median Y ms
 * the time from Flip pressed (150 ms after a release's last result) to the flipped view
 * painted, for the first flip after each of 5 releases and for the 5 flips after it.
 * CREASE_BENCH_ACTIONS=a,b,...: only these actions (by the names above).
 * CREASE_PREVIEW_REDUCTION=N: the window's "preview-reduction" (1: full-size previews).
 * CREASE_BENCH_STOP=F: end the process at the start of frame F's first write action (0:
 * the pair's size, 1: 4000×3000), printing /proc/self/smaps_rollup: under heaptrack, its
 * last snapshot is what was live then.
 * CREASE_BENCH_FRAME=F: only frame F (1: the editor opens the padded photos from the command
 * line, as `crease SN SE TN` would, and never saw the pair's own size).
 * CREASE_BENCH_VERBOSE: per edit timings: the worker's stages, the hand-over, the edit call
 * and the frame (before-paint to after-paint) that showed it. */

const char *const action_names[N_ACTIONS] = { "drag", "paint", "erase", "d0", "flip",
                                              "autosave", "save", "export-result",
                                              "export-sheet", "export-png" };
/* What the export actions write, in the save folder. */
const char *const export_names[N_ACTIONS] = { [ACT_EXPORT_RESULT] = "result.jpg",
                                                     [ACT_EXPORT_SHEET] = "sheet.pdf",
                                                     [ACT_EXPORT_PNG] = "sheet.png" };
/* Before an action's first edit, after the exact result of the one before (or of the
 * opening): a hand takes longer than this to start a new drag or stroke, and the editor
 * uses the pause (the factorisation a re-solve needs, made while idle). */
#define PAUSE_BEFORE_MS 300

Bench bench;
static GPollFunc default_poll;
static gint64 poll_left;
static gint64 poll_left_cpu;  /* the main thread's CPU time then, µs */
static gboolean painted;      /* the frame clock painted in this iteration */
static Figures *handed_over;  /* a reply was taken in this iteration, for these figures */
static Figures *figured;      /* the side panel showed a result's figures in this iteration */

static gint64
thread_cpu_us (void)
{
  struct timespec ts;

  clock_gettime (CLOCK_THREAD_CPUTIME_ID, &ts);
  return (gint64) ts.tv_sec * G_USEC_PER_SEC + ts.tv_nsec / 1000;
}

Figures *
bench_figures (void)
{
  return &bench.fig[bench.frame][bench.action];
}

/* The iteration that took a reply ends: from its poll's return, so whatever the main
 * context dispatched with the reply counts, to the next poll, so that everything done
 * after "result-shown" counts too: the reply freed, and the window's size computed
 * again (X11 does it in an idle above every other source, and GLib skips the poll). */
static void
end_iteration (gint64 now, const char *what, double *max, double *cpu_max)
{
  double ms = (now - poll_left) / 1000.0, cpu = (thread_cpu_us () - poll_left_cpu) / 1000.0;

  *max = MAX (*max, ms);
  *cpu_max = MAX (*cpu_max, cpu);
  if (g_getenv ("CREASE_BENCH_VERBOSE"))
    printf ("  %s %s %.1f ms (cpu %.1f ms)\n", action_names[bench.action], what, ms, cpu);
}

static void
end_handover (gint64 now)
{
  end_iteration (now, "hand-over", &handed_over->handover_max, &handed_over->handover_cpu_max);
  handed_over = NULL;
}

/* The side panel's figures follow a result's first frame, in an iteration of their own. */
static void
end_figures (gint64 now)
{
  end_iteration (now, "figures", &figured->figures_max, &figured->figures_cpu_max);
  figured = NULL;
}

/* Main-loop iterations: the time from leaving one poll to entering the next. */
static int
timed_poll (GPollFD *fds, guint nfds, int timeout)
{
  gint64 now = g_get_monotonic_time ();
  int ret;

  if (bench.measuring && poll_left > 0)
    {
      double ms = (now - poll_left) / 1000.0;

      bench_figures ()->longest_iteration = MAX (bench_figures ()->longest_iteration, ms);
      if (ms > STALL_MS)
        bench_figures ()->stalls++;
      if (!painted)
        bench_figures ()->longest_unpainted = MAX (bench_figures ()->longest_unpainted, ms);
      if (!painted && ms > STALL_MS)
        bench_figures ()->stalls_unpainted++;
    }
  if (handed_over != NULL)
    end_handover (now);
  if (figured != NULL)
    end_figures (now);
  painted = FALSE;
  ret = default_poll (fds, nfds, timeout);
  poll_left = g_get_monotonic_time ();
  poll_left_cpu = thread_cpu_us ();
  return ret;
}

static gboolean
watchdog (gpointer data)
{
  fprintf (stderr, "bench-responsiveness: no progress for 300 s (%s, frame %d, edit %d, phase %d): %s\n",
           action_names[bench.action], bench.frame, bench.edit, bench.phase,
           bench.window ? crease_window_get_message (bench.window) : "no window");
  exit (1);
}

static void
progress (void)
{
  if (bench.watchdog)
    g_source_remove (bench.watchdog);
  bench.watchdog = g_timeout_add_seconds (300, watchdog, NULL);
}

static void
finish (void)
{
  bench.measuring = FALSE;
  bench.phase = DONE;
  bench_print_figures ();
  if (bench.frame_dir)
    {
      g_autoptr (GDir) dir = g_dir_open (bench.frame_dir, 0, NULL);
      const char *name;

      while (dir && (name = g_dir_read_name (dir)))
        {
          g_autofree char *path = g_build_filename (bench.frame_dir, name, NULL);
          g_unlink (path);
        }
      g_rmdir (bench.frame_dir);
    }
  if (bench.save_dir)
    {
      g_autofree char *path = g_build_filename (bench.save_dir, "bench.crease", NULL);

      g_unlink (path);
      for (int a = 0; a < N_ACTIONS; a++)
        if (export_names[a])
          {
            g_autofree char *exported = g_build_filename (bench.save_dir, export_names[a], NULL);

            g_unlink (exported);
          }
      g_rmdir (bench.save_dir);
    }
  g_application_quit (g_application_get_default ());
}

/* The stroke starts on the painted pixel nearest the mouth corner and runs away from the
 * nose tip, so that it grows that region. */
static void
plan_stroke (void)
{
  CreaseDocument *doc = crease_window_get_document (bench.window);
  const CreaseLabels *labels = crease_document_get_labels (doc);
  const CreaseLandmarks *lm = crease_document_get_landmarks (doc, CREASE_ROLE_SE);
  CreasePoint corner = lm->points[MOVED_LANDMARK], centre = lm->points[30];   /* the nose tip */
  double best = G_MAXDOUBLE, len;

  for (int y = 0; y < labels->height; y++)
    for (int x = 0; x < labels->width; x++)
      {
        double d = hypot (x - corner.x, y - corner.y);

        if (labels->data[y * labels->width + x] && d < best)
          {
            best = d;
            bench.dab_start = (CreasePoint) { x, y };
            bench.region = labels->data[y * labels->width + x];
          }
      }
  bench.dab_dir = (CreasePoint) { corner.x - centre.x, corner.y - centre.y };
  len = hypot (bench.dab_dir.x, bench.dab_dir.y);
  bench.dab_dir.x /= len;
  bench.dab_dir.y /= len;
}

static CreasePoint
dab_at (int k)
{
  return (CreasePoint) { bench.dab_start.x + k * DAB_STEP * bench.dab_dir.x,
                         bench.dab_start.y + k * DAB_STEP * bench.dab_dir.y };
}


/* A round of the flip action: the landmark moved a step and released, as a drag ends. */
static gboolean
flip_release (gpointer data)
{
  CreaseLandmarkTool *tool = crease_window_get_landmark_tool (bench.window, CREASE_ROLE_SE);
  int round = bench_figures ()->first_flip_ms->len;
  double angle = (round + 1) * 2 * G_PI / FLIP_ROUNDS;
  CreasePoint to = { bench.origin.x + 3 * cos (angle), bench.origin.y + 3 * sin (angle) };

  bench.flips = 0;
  bench.phase = WAIT_FLIP_RESULT;
  crease_landmark_tool_begin_move (tool, MOVED_LANDMARK);
  crease_landmark_tool_move_to (tool, to);
  crease_landmark_tool_end_move (tool);
  return G_SOURCE_REMOVE;
}

/* The key press: the flipped view is painted in the next frame, or once the textures it
 * asked the worker for have come (the window is busy until then). */
static gboolean
flip_press (gpointer data)
{
  gboolean busy;

  bench.t0 = g_get_monotonic_time ();
  gtk_widget_activate_action (GTK_WIDGET (bench.window), "win.flip", NULL);
  g_object_get (bench.window, "busy", &busy, NULL);
  bench.phase = busy ? WAIT_FLIP_ANSWER : WAIT_FLIP_PAINT;
  return G_SOURCE_REMOVE;
}

static void
on_busy (GObject *window, GParamSpec *pspec, gpointer data)
{
  gboolean busy;

  g_object_get (window, "busy", &busy, NULL);
  if (bench.phase == WAIT_FLIP_ANSWER && !busy)
    bench.phase = WAIT_FLIP_PAINT;
}

/* A flip painted: the next one, or the next round, or the next action. */
static void
flip_painted (void)
{
  double ms = (g_get_monotonic_time () - bench.t0) / 1000.0;

  g_array_append_val (bench.flips++ == 0 ? bench_figures ()->first_flip_ms : bench_figures ()->later_flip_ms,
                      ms);
  if (g_getenv ("CREASE_BENCH_VERBOSE"))
    printf ("  flip %d of round %u on screen %.1f ms\n", bench.flips,
            bench_figures ()->first_flip_ms->len, ms);
  bench.phase = WAIT_FLIP_PRESS;
  if (bench.flips <= FLIPS_AFTER)
    g_timeout_add (FLIP_AGAIN_MS, flip_press, NULL);
  else if (bench_figures ()->first_flip_ms->len < FLIP_ROUNDS)
    g_idle_add (flip_release, NULL);
  else
    {
      bench_figures ()->peak_mb = bench_memory_mb ("VmHWM");
      bench_next_action ();
    }
}

static void
begin_action (void)
{
  CreaseDocument *doc = crease_window_get_document (bench.window);

  bench.edit = 0;
  switch (bench.action)
    {
    case ACT_DRAG:
      bench.origin = crease_document_get_landmarks (doc, CREASE_ROLE_SE)->points[MOVED_LANDMARK];
      crease_landmark_tool_begin_move (crease_window_get_landmark_tool (bench.window, CREASE_ROLE_SE),
                                       MOVED_LANDMARK);
      break;
    case ACT_PAINT:
      plan_stroke ();
      crease_document_begin_group (doc);
      break;
    case ACT_ERASE:
      crease_document_begin_group (doc);
      break;
    case ACT_D0:
      bench.d0 = crease_document_get_params (doc)->d0;
      break;
    case ACT_FLIP:
      bench.origin = crease_document_get_landmarks (doc, CREASE_ROLE_SE)->points[MOVED_LANDMARK];
      bench_reset_peak ();
      bench_figures ()->resident_mb = bench_memory_mb ("VmRSS");
      /* No longer the last action's phase, whose frames would end this one too. */
      bench.phase = WAIT_FLIP_RESULT;
      g_idle_add (flip_release, NULL);
      break;
    case ACT_AUTOSAVE:
    case ACT_SAVE:
    case ACT_EXPORT_RESULT:
    case ACT_EXPORT_SHEET:
    case ACT_EXPORT_PNG:
      bench_begin_write ();
      break;
    case N_ACTIONS:
      g_assert_not_reached ();
    }
}

/* One edit as the tool makes it: a motion event of the drag, a dab, a spin-button step. */
static void
edit (void)
{
  CreaseDocument *doc = crease_window_get_document (bench.window);
  int k = bench.edit;
  gint64 start = g_get_monotonic_time ();

  bench.t0 = start;
  switch (bench.action)
    {
    case ACT_DRAG:
      {
        /* A small circle around the start, as a hand would move it. */
        double angle = k * 2 * G_PI / 12;
        CreasePoint to = { bench.origin.x + 4 * cos (angle), bench.origin.y + 4 * sin (angle) };

        crease_landmark_tool_move_to (crease_window_get_landmark_tool (bench.window, CREASE_ROLE_SE),
                                      to);
        break;
      }
    case ACT_PAINT:
    case ACT_ERASE:
      crease_document_paint (doc, dab_at (MAX (k - 1, 0)), dab_at (k), DAB_RADIUS,
                             bench.action == ACT_PAINT ? bench.region : 0);
      break;
    case ACT_D0:
      {
        CreaseParams params = *crease_document_get_params (doc);

        params.d0 = bench.d0 + 0.25 * (k + 1);
        crease_document_set_params (doc, &params, "d0");
        break;
      }
    case ACT_FLIP:
    case ACT_AUTOSAVE:
    case ACT_SAVE:
    case ACT_EXPORT_RESULT:
    case ACT_EXPORT_SHEET:
    case ACT_EXPORT_PNG:
    case N_ACTIONS:
      g_assert_not_reached ();
    }
  bench.call_ms = (g_get_monotonic_time () - start) / 1000.0;
  bench_figures ()->submit_max = MAX (bench_figures ()->submit_max, bench.call_ms);
  bench.phase = WAIT_EDIT;
}

static gboolean
edit_idle (gpointer data)
{
  edit ();
  return G_SOURCE_REMOVE;
}

/* The release: the drag or stroke ends and the editor runs the exact pipeline. */
static void
end_action (void)
{
  CreaseDocument *doc = crease_window_get_document (bench.window);

  bench.phase = WAIT_FINAL;
  bench.final_shown = FALSE;
  bench.exact_shown = FALSE;
  bench.exact_painted = FALSE;
  bench.t0 = g_get_monotonic_time ();
  switch (bench.action)
    {
    case ACT_DRAG:
      crease_landmark_tool_end_move (crease_window_get_landmark_tool (bench.window, CREASE_ROLE_SE));
      break;
    case ACT_PAINT:
    case ACT_ERASE:
      crease_document_end_group (doc);
      break;
    case ACT_D0:
      /* Every d0 change already ran exactly: its release is the last one's result. */
      bench_figures ()->release_ms = g_array_index (bench_figures ()->screen_ms, double,
                                              bench_figures ()->screen_ms->len - 1);
      bench_figures ()->complete_ms = bench_figures ()->release_ms;
      bench.final_shown = TRUE;
      break;
    case ACT_FLIP:
    case ACT_AUTOSAVE:
    case ACT_SAVE:
    case ACT_EXPORT_RESULT:
    case ACT_EXPORT_SHEET:
    case ACT_EXPORT_PNG:
    case N_ACTIONS:
      g_assert_not_reached ();
    }
}

static void load_frame (void);

/* CREASE_BENCH_FRAME: only frame @frame */
static gboolean
only_frame (int frame)
{
  const char *only = g_getenv ("CREASE_BENCH_FRAME");

  return only != NULL && atoi (only) == frame;
}

static gboolean
action_wanted (Action action)
{
  const char *only = g_getenv ("CREASE_BENCH_ACTIONS");
  g_auto (GStrv) names = only ? g_strsplit (only, ",", -1) : NULL;

  return names == NULL || g_strv_contains ((const char *const *) names, action_names[action]);
}

/* From bench.action on, starts the first action wanted; FALSE when none is left. */
static gboolean
start_action (void)
{
  for (; bench.action < N_ACTIONS; bench.action++)
    {
      if (!action_wanted (bench.action))
        {
          bench_figures ()->skipped = TRUE;
          continue;
        }
      bench.measuring = TRUE;
      begin_action ();
      if (bench.action < N_LIVE)
        {
          /* No longer the last action's phase, whose frames would end this one too. */
          bench.phase = WAIT_PAUSE;
          g_timeout_add (PAUSE_BEFORE_MS, edit_idle, NULL);
        }
      return TRUE;
    }
  return FALSE;
}

void
bench_next_action (void)
{
  bench.measuring = FALSE;
  progress ();
  bench.action++;
  if (start_action ())
    return;
  if (bench.frame == 0 && !only_frame (0))
    {
      load_frame ();
      return;
    }
  finish ();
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
print_timings (const char *what, guint64 generation, const CreaseResult *result)
{
  g_autoptr (GString) s = g_string_new (NULL);

  for (guint i = 0; i < result->timings->len; i++)
    {
      const CreaseTiming *t = &g_array_index (result->timings, CreaseTiming, i);
      g_string_append_printf (s, " %s=%.1f", t->stage, t->ms);
    }
  printf ("  %s %s %" G_GUINT64_FORMAT ":%s\n", action_names[bench.action], what, generation,
          s->str);
}

static void
on_result_shown (CreaseWindow *window, guint64 generation, CreaseResult *result, gpointer data)
{
  if (bench.measuring && bench.phase == WAIT_EDIT)
    {
      double ms = crease_result_total_ms (result);

      g_array_append_val (bench_figures ()->worker_ms, ms);
      if (g_getenv ("CREASE_BENCH_VERBOSE"))
        print_timings ("result", generation, result);
    }
  /* The release's exact results, stage by stage: the last preview was painted before
   * the release, so every result from then on is exact. */
  if (bench.phase == WAIT_FINAL)
    bench.exact_shown = TRUE;
  if (bench.measuring && bench.phase == WAIT_FINAL && g_getenv ("CREASE_BENCH_VERBOSE"))
    print_timings ("exact", generation, result);
  if (bench.phase == WAIT_FIRST && settled (window))
    {
      bench.width = result->frame_width;
      bench.height = result->frame_height;
      bench.action = ACT_DRAG;
      progress ();
      if (!start_action ())
        {
          bench.action = N_ACTIONS - 1;
          bench_next_action ();
        }
    }
  else if (bench.phase == WAIT_EDIT && settled (window))
    bench.phase = WAIT_PAINT;
  else if (bench.phase == WAIT_FINAL && settled (window))
    bench.final_shown = TRUE;
  else if (bench.phase == WAIT_FLIP_RESULT && settled (window))
    {
      bench.phase = WAIT_FLIP_PRESS;
      g_timeout_add (FLIP_DELAY_MS, flip_press, NULL);
    }
}

static void
on_figures_pending (GObject *window, GParamSpec *pspec, gpointer data)
{
  gboolean pending;

  g_object_get (window, "figures-pending", &pending, NULL);
  if (bench.measuring && poll_left > 0 && !pending)
    figured = bench_figures ();
}

/* Every reply that answers a request (a result, or a view's textures) tells it. */
static void
on_answered (GObject *window, GParamSpec *pspec, gpointer data)
{
  if (bench.measuring && poll_left > 0)
    handed_over = bench_figures ();
}

static void
on_after_paint (GdkFrameClock *clock, gpointer data)
{
  double ms;

  /* The editor shows what is on screen exactly first, then the other methods. */
  if (bench.phase == WAIT_FINAL && bench.exact_shown && !bench.exact_painted)
    {
      bench.exact_painted = TRUE;
      if (bench.action != ACT_D0)
        bench_figures ()->release_ms = (g_get_monotonic_time () - bench.t0) / 1000.0;
    }
  if (bench.phase == WAIT_FINAL && bench.final_shown)
    {
      if (bench.action != ACT_D0)
        bench_figures ()->complete_ms = (g_get_monotonic_time () - bench.t0) / 1000.0;
      bench_next_action ();
      return;
    }
  if (bench.phase == WAIT_FLIP_PAINT)
    {
      flip_painted ();
      return;
    }
  if (bench.phase != WAIT_PAINT)
    return;
  ms = (g_get_monotonic_time () - bench.t0) / 1000.0;
  g_array_append_val (bench_figures ()->screen_ms, ms);
  if (g_getenv ("CREASE_BENCH_VERBOSE"))
    printf ("  %s edit %d on screen %.1f ms (edit call %.1f ms, frame %.1f ms)\n",
            action_names[bench.action], bench.edit, ms, bench.call_ms,
            (g_get_monotonic_time () - bench.frame_start) / 1000.0);
  if (++bench.edit < N_EDITS)
    {
      /* Let the frame finish before the next edit, as between two motion events. */
      bench.phase = WAIT_EDIT;
      g_idle_add_full (G_PRIORITY_DEFAULT, edit_idle, NULL, NULL);
      return;
    }
  end_action ();
  if (bench.final_shown)
    bench_next_action ();
}

static void
on_before_paint (GdkFrameClock *clock, gpointer data)
{
  bench.frame_start = g_get_monotonic_time ();
  painted = TRUE;
}

static void
on_map (GtkWidget *widget, gpointer data)
{
  GdkFrameClock *clock = gtk_widget_get_frame_clock (widget);

  g_signal_connect (clock, "before-paint", G_CALLBACK (on_before_paint), NULL);
  g_signal_connect (clock, "after-paint", G_CALLBACK (on_after_paint), NULL);
}

static void
on_window_added (GtkApplication *app, GtkWindow *window, gpointer data)
{
  if (!CREASE_IS_WINDOW (window) || bench.window != NULL)
    return;
  bench.window = CREASE_WINDOW (window);
  if (bench.reduction > 0)
    g_object_set (window, "preview-reduction", bench.reduction, NULL);
  /* Autosave runs only in its own action. */
  bench_set_autosave_interval (0);
  g_signal_connect (window, "result-shown", G_CALLBACK (on_result_shown), NULL);
  g_signal_connect (window, "notify::busy", G_CALLBACK (on_busy), NULL);
  g_signal_connect (window, "notify::result-generation", G_CALLBACK (on_answered), NULL);
  g_signal_connect (window, "notify::figures-pending", G_CALLBACK (on_figures_pending), NULL);
  g_signal_connect (window, "map", G_CALLBACK (on_map), NULL);
}

static const char *const photo_files[4] = { "neutral/136.jpg", "smiling/136.jpg",
                                            "neutral/002.jpg", "smiling/136.labels.png" };

static char *
photo_path (int i)
{
  const char *dir = g_getenv ("CREASE_FACES_DIR") ? g_getenv ("CREASE_FACES_DIR")
                                                  : "tests/data/faces";

  return g_build_filename (dir, photo_files[i], NULL);
}

/* The same pair padded into a 4000×3000 frame (written, not timed): its four paths. */
static void
write_frame (char *paths[4])
{
  g_autoptr (GError) error = NULL;
  char *photos[4];
  gboolean ok;

  for (int i = 0; i < 4; i++)
    photos[i] = photo_path (i);
  bench.frame_dir = g_dir_make_tmp ("crease-bench-live-XXXXXX", &error);
  ok = bench.frame_dir != NULL
       && crease_bench_write_frame ((const char *const *) photos, FRAME_W, FRAME_H,
                                    bench.frame_dir, &error);
  for (int i = 0; i < 4; i++)
    g_free (photos[i]);
  if (!ok)
    {
      fprintf (stderr, "bench-responsiveness: the padded frame: %s\n", error->message);
      exit (1);
    }
  crease_bench_frame_paths (bench.frame_dir, paths);
}

/* The padded frame loaded as a project brings its photos in. */
static void
load_frame (void)
{
  g_autoptr (GError) error = NULL;
  char *paths[4];
  CreaseInputs inputs;
  gboolean ok = TRUE;

  write_frame (paths);
  crease_inputs_init (&inputs);
  for (int i = 0; ok && i < 3; i++)
    {
      g_autofree char *pts = g_strdup (paths[i]);

      strcpy (pts + strlen (pts) - 4, ".pts");
      ok = (inputs.image[i] = crease_image_load_rgb8 (paths[i], &error)) != NULL
           && (inputs.landmarks[i] = crease_landmarks_load (pts, &error)) != NULL;
    }
  ok = ok && (inputs.labels = crease_labels_load (paths[3], &error)) != NULL;
  for (int i = 0; i < 4; i++)
    g_free (paths[i]);
  if (!ok)
    {
      fprintf (stderr, "bench-responsiveness: the padded frame: %s\n", error->message);
      exit (1);
    }
  bench.frame = 1;
  bench.phase = WAIT_FIRST;
  progress ();
  crease_window_load_inputs (bench.window, &inputs);
  crease_inputs_clear (&inputs);
}

int
main (int argc, char **argv)
{
  g_autoptr (CreaseApplication) app = NULL;
  g_autoptr (GPtrArray) args = g_ptr_array_new_with_free_func (g_free);
  int status;

  setlocale (LC_ALL, "");
  bindtextdomain (GETTEXT_PACKAGE, LOCALEDIR);
  bind_textdomain_codeset (GETTEXT_PACKAGE, "UTF-8");
  textdomain (GETTEXT_PACKAGE);

  /* The photos as `crease SN SE TN` opens them, with the .pts and labels beside. */
  bench = (Bench) { .phase = WAIT_FIRST };
  g_ptr_array_add (args, g_strdup (argc > 0 ? argv[0] : "crease-bench-responsiveness"));
  if (only_frame (1))
    {
      char *paths[4];

      write_frame (paths);
      for (int r = 0; r < 3; r++)
        g_ptr_array_add (args, paths[r]);
      g_free (paths[3]);
      bench.frame = 1;
    }
  for (int r = 0; r < 3 && !only_frame (1); r++)
    {
      char *path = photo_path (r);

      if (!g_file_test (path, G_FILE_TEST_IS_REGULAR))
        {
          fprintf (stderr, "bench-responsiveness: %s is missing (set CREASE_FACES_DIR)\n", path);
          return 1;
        }
      g_ptr_array_add (args, path);
    }
  g_ptr_array_add (args, NULL);

  if (g_getenv ("CREASE_PREVIEW_REDUCTION"))
    bench.reduction = CLAMP (atoi (g_getenv ("CREASE_PREVIEW_REDUCTION")), 1, 8);
  for (int f = 0; f < 2; f++)
    for (int a = 0; a < N_ACTIONS; a++)
      {
        bench.fig[f][a].worker_ms = g_array_new (FALSE, FALSE, sizeof (double));
        bench.fig[f][a].screen_ms = g_array_new (FALSE, FALSE, sizeof (double));
        bench.fig[f][a].first_flip_ms = g_array_new (FALSE, FALSE, sizeof (double));
        bench.fig[f][a].later_flip_ms = g_array_new (FALSE, FALSE, sizeof (double));
        bench.fig[f][a].skipped = only_frame (1 - f);
      }
  bench.save_dir = g_dir_make_tmp ("crease-bench-save-XXXXXX", NULL);
  if (bench.save_dir == NULL)
    {
      fprintf (stderr, "bench-responsiveness: cannot make a temporary folder\n");
      return 1;
    }
  default_poll = g_main_context_get_poll_func (NULL);
  g_main_context_set_poll_func (NULL, timed_poll);
  progress ();

  app = crease_application_new ();
  /* This process alone: never a window in an editor already running. */
  g_application_set_flags (G_APPLICATION (app),
                           g_application_get_flags (G_APPLICATION (app)) | G_APPLICATION_NON_UNIQUE);
  g_signal_connect (app, "window-added", G_CALLBACK (on_window_added), NULL);
  status = g_application_run (G_APPLICATION (app), (int) args->len - 1, (char **) args->pdata);
  return bench.phase == DONE ? status : 1;
}
