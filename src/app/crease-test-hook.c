/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The GUI test's window state file (CREASE_TEST_STATE), written after each painted result. */
#include "config.h"

#include "crease-regions.h"
#include "crease-test-hook.h"
#include "crease-window-detect.h"
#include "crease-window.h"
#include "crease-window-project.h"

typedef struct {
  char *path;
  guint64 generation;
  guint64 painted;
  gboolean due;
  GdkFrameClock *clock;
  char *error;
} Hook;

static void
hook_free (gpointer data)
{
  Hook *hook = data;

  g_free (hook->path);
  g_free (hook->error);
  g_free (hook);
}

static void
append_landmarks (GString *s, const char *key, const CreaseLandmarks *lm)
{
  if (lm == NULL)
    return;
  g_string_append_printf (s, "landmarks.%s=", key);
  for (int i = 0; i < lm->n; i++)
    g_string_append_printf (s, "%s%.3f,%.3f", i ? "," : "", lm->points[i].x, lm->points[i].y);
  g_string_append_c (s, '\n');
}

/* Pixel counts of labels 1..8: the test sees the region map change without pixels. */
static void
append_labels (GString *s, const CreaseLabels *labels)
{
  gsize counts[CREASE_MAX_REGIONS] = { 0 };

  if (labels != NULL)
    crease_labels_histogram (labels, counts);
  g_string_append (s, "labels=");
  for (int r = 1; r <= CREASE_DOCUMENT_MAX_REGIONS; r++)
    g_string_append_printf (s, "%s%" G_GSIZE_FORMAT, r > 1 ? "," : "", counts[r]);
  g_string_append_c (s, '\n');
}

static void
append_bounds (GString *s, const char *key, GtkWidget *widget, CreaseWindow *window,
               double sx, double sy)
{
  graphene_rect_t b;

  if (widget != NULL && gtk_widget_compute_bounds (widget, GTK_WIDGET (window), &b))
    g_string_append_printf (s, "%s=%.1f,%.1f,%.1f,%.1f\n", key, b.origin.x + sx,
                            b.origin.y + sy, b.size.width, b.size.height);
}

static void
write_state (CreaseWindow *window, Hook *hook)
{
  static const char *names[CREASE_N_ROLES] = { "sn", "se", "tn", "te" };
  GString *s = g_string_new (NULL);
  CreaseDocument *doc = crease_window_get_document (window);
  const CreaseResult *result = crease_window_get_result (window);
  double sx = 0, sy = 0;
  g_autoptr (GError) error = NULL;
  g_autofree char *message = NULL;

  gtk_native_get_surface_transform (GTK_NATIVE (window), &sx, &sy);
  g_string_append_printf (s, "generation=%" G_GUINT64_FORMAT "\n", hook->generation);
  g_string_append_printf (s, "submitted=%" G_GUINT64_FORMAT "\n", crease_window_get_submitted (window));
  g_string_append_printf (s, "shown=%" G_GUINT64_FORMAT "\n", crease_window_get_shown (window));
  g_string_append_printf (s, "busy=%d\n", crease_worker_busy (crease_window_get_worker (window)));
  g_string_append_printf (s, "revision=%" G_GUINT64_FORMAT "\n", crease_document_get_revision (doc));
  g_string_append_printf (s, "cord_label=%s\n",
                          crease_side_panel_get_cord_text (crease_window_get_side_panel (window)));
  message = g_strdup (crease_window_get_message (window));
  g_strdelimit (message, "\n", ' ');   /* one line per key */
  g_string_append_printf (s, "message=%s\n", message);
  g_string_append_printf (s, "title=%s\n", gtk_window_get_title (GTK_WINDOW (window)));
  if (gtk_widget_get_visible (crease_window_get_message_action (window)) && *message != '\0')
    append_bounds (s, "button.message_action", crease_window_get_message_action (window),
                   window, sx, sy);
  g_string_append_printf (s, "suggested=%d\n", crease_window_get_suggested_regions (window));
  g_string_append_printf (s, "detect_busy=%d\n", crease_window_detect_busy (window));
  g_free (message);
  message = g_strdup (crease_window_get_detect_message (window));
  g_strdelimit (message, "\n", ' ');
  g_string_append_printf (s, "detect_message=%s\n", message);
  append_labels (s, crease_document_get_labels (doc));
  append_bounds (s, "button.accept", crease_window_get_suggestion_button (window, TRUE), window, sx, sy);
  append_bounds (s, "button.discard", crease_window_get_suggestion_button (window, FALSE), window, sx, sy);
  g_string_append_printf (s, "window_width=%d\nwindow_height=%d\n",
                          gtk_widget_get_width (GTK_WIDGET (window)),
                          gtk_widget_get_height (GTK_WIDGET (window)));
  for (int r = 0; r < CREASE_N_ROLES; r++)
    {
      CreaseCanvas *canvas = crease_window_get_canvas (window, r);
      const CreaseViewTransform *vt = crease_canvas_get_transform (canvas);
      graphene_rect_t b;

      if (!gtk_widget_compute_bounds (GTK_WIDGET (canvas), GTK_WIDGET (window), &b))
        continue;
      /* Surface coordinates: the window's origin plus its (CSD) surface offset. */
      g_string_append_printf (s, "view.%s=%.1f,%.1f,%.1f,%.1f\n", names[r], b.origin.x + sx,
                              b.origin.y + sy, b.size.width, b.size.height);
      g_string_append_printf (s, "transform.%s=%.6f,%.3f,%.3f\n", names[r], vt->scale,
                              vt->offset_x, vt->offset_y);
    }
  for (int r = 0; r < 3; r++)
    append_landmarks (s, names[r], crease_document_get_landmarks (doc, r));
  if (result)
    append_landmarks (s, "te", result->landmarks_te);

  if (!g_file_set_contents (hook->path, s->str, s->len, &error))
    g_warning ("Cannot write the test state %s: %s", hook->path, error->message);
  g_string_free (s, TRUE);
}

static void
on_after_paint (GdkFrameClock *clock, CreaseWindow *window)
{
  Hook *hook = g_object_get_data (G_OBJECT (window), "crease-test-hook");

  if (hook == NULL || !hook->due)
    return;
  hook->due = FALSE;
  write_state (window, hook);
}

void
crease_test_hook_write (CreaseWindow *window, guint64 generation)
{
  const char *path = g_getenv ("CREASE_TEST_STATE");
  Hook *hook;

  if (path == NULL || *path == '\0')
    return;
  hook = g_object_get_data (G_OBJECT (window), "crease-test-hook");
  if (hook == NULL)
    {
      hook = g_new0 (Hook, 1);
      hook->path = g_strdup (path);
      g_object_set_data_full (G_OBJECT (window), "crease-test-hook", hook, hook_free);
    }
  if (hook->clock == NULL && gtk_widget_get_frame_clock (GTK_WIDGET (window)))
    {
      hook->clock = gtk_widget_get_frame_clock (GTK_WIDGET (window));
      /* Disconnected with the window; the clock outlives no window it paints. */
      g_signal_connect_object (hook->clock, "after-paint", G_CALLBACK (on_after_paint), window, 0);
    }
  hook->generation = generation;
  hook->due = TRUE;
  if (hook->clock == NULL)
    write_state (window, hook);
  gtk_widget_queue_draw (GTK_WIDGET (window));
}
