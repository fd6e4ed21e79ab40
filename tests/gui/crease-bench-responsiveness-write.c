/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The live benchmark's write actions: autosave, save and the exports, timed from their
 * start to the file on disk, with the editor's memory then. */
#include "config.h"

#include <glib/gstdio.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "crease-bench-responsiveness.h"
#include "crease-window-project.h"

#define WRITE_SETTLE_MS 300   /* measured on after the file is on disk */

void
bench_set_autosave_interval (int seconds)
{
  GSettings *settings = crease_window_get_settings (bench.window);

  if (settings)
    g_settings_set_int (settings, "autosave-interval", seconds);
}

/* The window's recovery copy, once one is on disk (the folder is the bench's own). */
static char *
autosave_copy (void)
{
  g_autofree char *dir = g_build_filename (g_get_user_cache_dir (), "crease", NULL);
  g_autoptr (GDir) d = g_dir_open (dir, 0, NULL);
  const char *name;

  while (d && (name = g_dir_read_name (d)))
    if (g_str_has_prefix (name, "autosave-") && g_str_has_suffix (name, ".crease"))
      return g_build_filename (dir, name, NULL);
  return NULL;
}

static void
remove_autosave_copies (void)
{
  g_autofree char *copy = NULL;

  while ((copy = autosave_copy ()) != NULL)
    {
      g_unlink (copy);
      g_clear_pointer (&copy, g_free);
    }
}

/* VmRSS or VmHWM of this process, in MB. */
double
bench_memory_mb (const char *field)
{
  g_autofree char *status = NULL;
  const char *at;

  if (!g_file_get_contents ("/proc/self/status", &status, NULL, NULL)
      || (at = strstr (status, field)) == NULL)
    return NAN;
  return g_ascii_strtod (at + strlen (field) + 1, NULL) / 1024.0;
}

void
bench_reset_peak (void)
{
  FILE *f = fopen ("/proc/self/clear_refs", "w");

  if (f)
    {
      fputs ("5", f);
      fclose (f);
    }
}

static gboolean
write_done (gpointer data)
{
  bench_figures ()->peak_mb = bench_memory_mb ("VmHWM");
  if (bench.action == ACT_AUTOSAVE)
    bench_set_autosave_interval (0);
  bench_next_action ();
  return G_SOURCE_REMOVE;
}

/* Every 5 ms, as the bench waits for the file: the main loop runs between. */
static gboolean
poll_written (gpointer data)
{
  g_autofree char *copy = bench.action == ACT_AUTOSAVE ? autosave_copy () : NULL;
  const char *path = bench.action == ACT_AUTOSAVE ? copy : bench.written;

  if (path == NULL || !g_file_test (path, G_FILE_TEST_IS_REGULAR))
    return G_SOURCE_CONTINUE;
  bench_figures ()->written_ms = (g_get_monotonic_time () - bench.t0) / 1000.0;
  g_timeout_add (WRITE_SETTLE_MS, write_done, NULL);
  return G_SOURCE_REMOVE;
}

static gboolean
save_idle (gpointer data)
{
  crease_window_save_project (bench.window, bench.written);
  return G_SOURCE_REMOVE;
}

static gboolean
export_idle (gpointer data)
{
  CreaseExportKind kind = bench.action == ACT_EXPORT_RESULT ? CREASE_EXPORT_RESULT
                                                            : CREASE_EXPORT_SHEET;

  if (!crease_window_export_file (bench.window, kind, bench.written, FALSE))
    {
      fprintf (stderr, "bench-responsiveness: %s did not start: %s\n",
               action_names[bench.action], crease_window_get_message (bench.window));
      exit (1);
    }
  return G_SOURCE_REMOVE;
}

/* Autosave: a change no run follows (a region renamed), then the 1 s timer. Save: the
 * project saved under a new name, as Save As does. */
/* CREASE_BENCH_STOP=F: the process ends here, at frame F's first write action, after
 * printing its memory map's totals: what heaptrack then shows is what was live. */
static void
maybe_stop (void)
{
  const char *stop = g_getenv ("CREASE_BENCH_STOP");
  g_autofree char *rollup = NULL;

  if (stop == NULL || atoi (stop) != bench.frame)
    return;
  printf ("live stop at %s, frame %d: resident %.0f MB\n", action_names[bench.action],
          bench.frame, bench_figures ()->resident_mb);
  if (g_file_get_contents ("/proc/self/smaps_rollup", &rollup, NULL, NULL))
    fputs (rollup, stdout);
  fflush (stdout);
  _exit (0);
}

void
bench_begin_write (void)
{
  CreaseDocument *doc = crease_window_get_document (bench.window);
  g_autofree char *name = g_strdup_printf ("bench %u", ++bench.renames);

  bench.phase = WAIT_FILE;
  bench_figures ()->written_ms = -1;
  /* The peak from here (writing 5 to clear_refs resets VmHWM). */
  bench_reset_peak ();
  bench_figures ()->resident_mb = bench_memory_mb ("VmRSS");
  maybe_stop ();
  bench.t0 = g_get_monotonic_time ();
  if (bench.action == ACT_AUTOSAVE)
    {
      remove_autosave_copies ();
      crease_document_set_region_name (doc, 1, name);
      bench_set_autosave_interval (1);
    }
  else
    {
      g_free (bench.written);
      bench.written = g_build_filename (bench.save_dir, export_names[bench.action]
                                                        ? export_names[bench.action]
                                                        : "bench.crease", NULL);
      g_unlink (bench.written);
      g_idle_add (export_names[bench.action] ? export_idle : save_idle, NULL);
    }
  g_timeout_add (5, poll_written, NULL);
}
