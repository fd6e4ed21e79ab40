/* SPDX-License-Identifier: GPL-3.0-or-later */
/* crease-test-editor's widget finding and the state file's plain lines, and what it reads of
 * the motion widgets: the timeline, a source sequence's bar, Export Animation. */
#include "config.h"

#include <string.h>

#include "crease-test-editor.h"

GtkWidget *
find (GtkWidget *root, Match match, const char *key)
{
  if (match (root, key))
    return root;
  for (GtkWidget *c = gtk_widget_get_first_child (root); c; c = gtk_widget_get_next_sibling (c))
    {
      GtkWidget *found = find (c, match, key);

      if (found)
        return found;
    }
  return NULL;
}

gboolean
by_name (GtkWidget *widget, const char *name)
{
  return g_strcmp0 (gtk_widget_get_name (widget), name) == 0;
}

gboolean
by_id (GtkWidget *widget, const char *id)
{
  return g_strcmp0 (gtk_buildable_get_buildable_id (GTK_BUILDABLE (widget)), id) == 0;
}

gboolean
by_action (GtkWidget *widget, const char *action)
{
  return GTK_IS_ACTIONABLE (widget)
         && g_strcmp0 (gtk_actionable_get_action_name (GTK_ACTIONABLE (widget)), action) == 0;
}

/* A label on screen with that style class (the header bar's popovers hold others). */
gboolean
by_shown_label (GtkWidget *widget, const char *css_class)
{
  return GTK_IS_LABEL (widget) && gtk_widget_has_css_class (widget, css_class)
         && gtk_widget_get_mapped (widget);
}

/* --- Lines of the state file --- */

gboolean
append_bounds (GString *s, const char *key, GtkWidget *widget, GtkWidget *window)
{
  graphene_rect_t b;
  double sx = 0, sy = 0;

  if (widget == NULL || !gtk_widget_compute_bounds (widget, window, &b))
    return FALSE;
  gtk_native_get_surface_transform (GTK_NATIVE (window), &sx, &sy);
  g_string_append_printf (s, "%s=%.1f,%.1f,%.1f,%.1f\n", key, b.origin.x + sx,
                          b.origin.y + sy, b.size.width, b.size.height);
  return TRUE;
}

void
append_line (GString *s, const char *key, const char *value)
{
  g_autofree char *line = g_strdup (value ? value : "");

  g_strdelimit (line, "\n", ' ');   /* one line per key */
  g_string_append_printf (s, "%s=%s\n", key, line);
}

/* The timeline: the playhead, its label, playing or not, and where its controls are. */
void
append_timeline (GString *s, GtkWidget *w)
{
  GtkWidget *scale = find (w, by_name, "timeline-scale");
  GtkWidget *play = find (w, by_name, "timeline-play");
  GtkWidget *label = find (w, by_name, "timeline-label");

  if (scale == NULL || play == NULL || label == NULL)
    return;
  g_string_append_printf (s, "timeline.frame=%d\n", (int) gtk_range_get_value (GTK_RANGE (scale)));
  g_string_append_printf (s, "timeline.playing=%d\n",
                          g_strcmp0 (gtk_button_get_icon_name (GTK_BUTTON (play)),
                                     "media-playback-pause-symbolic") == 0);
  append_line (s, "timeline.label", gtk_label_get_text (GTK_LABEL (label)));
  append_bounds (s, "button.timeline_play", play, w);
  append_bounds (s, "scale.timeline", scale, w);
  g_string_append_printf (s, "timeline.frames=%d\n",
                          (int) gtk_adjustment_get_upper (gtk_range_get_adjustment (GTK_RANGE (scale))) + 1);
  g_string_append_printf (s, "timeline.fill=%g\n", gtk_range_get_fill_level (GTK_RANGE (scale)));
}

/* A source sequence's bar: what it says, the neutral and key frames, where they are. */
void
append_sequence (GString *s, GtkWidget *w)
{
  GtkWidget *label = find (w, by_name, "sequence-label");
  GtkWidget *neutral = find (w, by_name, "sequence-neutral");
  GtkWidget *key = find (w, by_name, "sequence-key");

  if (label == NULL || neutral == NULL || key == NULL)
    return;
  g_string_append_printf (s, "sequence.shown=%d\n", gtk_widget_get_mapped (label));
  append_line (s, "sequence.label", gtk_label_get_text (GTK_LABEL (label)));
  g_string_append_printf (s, "sequence.neutral=%d\n",
                          gtk_spin_button_get_value_as_int (GTK_SPIN_BUTTON (neutral)));
  g_string_append_printf (s, "sequence.key=%d\n",
                          gtk_spin_button_get_value_as_int (GTK_SPIN_BUTTON (key)));
  append_bounds (s, "spin.sequence_neutral", neutral, w);
  append_bounds (s, "spin.sequence_key", key, w);
  if (find (w, by_name, "sequence-stop"))
    append_bounds (s, "button.sequence_stop", find (w, by_name, "sequence-stop"), w);
}

/* Export Animation, when it is open over @window. */
static GtkWidget *
animation_dialog (CreaseWindow *window)
{
  GList *all = gtk_window_list_toplevels ();
  GtkWidget *found = NULL;

  for (GList *l = all; l != NULL && found == NULL; l = l->next)
    if (by_name (l->data, "animation-dialog") && gtk_widget_get_mapped (l->data)
        && gtk_window_get_transient_for (l->data) == GTK_WINDOW (window))
      found = l->data;
  g_list_free (all);
  return found;
}

/* Whether it exports, its progress and its status, on one line ("1|Frame 3 of 48|"): the
 * poll compares them. */
char *
dialog_text (CreaseWindow *window)
{
  GtkWidget *d = animation_dialog (window);
  GtkWidget *status, *progress;
  const char *shown;

  if (d == NULL)
    return g_strdup ("");
  status = find (d, by_name, "animation-status");
  progress = find (d, by_name, "animation-progress");
  shown = gtk_progress_bar_get_text (GTK_PROGRESS_BAR (progress));
  return g_strdup_printf ("%d|%s|%s", gtk_widget_get_visible (progress), shown ? shown : "",
                          gtk_label_get_text (GTK_LABEL (status)));
}

/* Its fields, in the dialog's own surface coordinates (the test finds its origin), one
 * "dialog.NAME=x,y,w,h" line each ("" when it is not open). */
char *
dialog_fields (CreaseWindow *window)
{
  static const char *names[] = { "animation-format", "animation-frames", "animation-fps",
                                 "animation-size", "animation-file", "animation-export",
                                 "animation-cancel" };
  GtkWidget *d = animation_dialog (window);
  GString *s = g_string_new (NULL);

  for (guint i = 0; d != NULL && i < G_N_ELEMENTS (names); i++)
    {
      g_autofree char *key = g_strconcat ("dialog.", names[i] + strlen ("animation-"), NULL);

      append_bounds (s, key, find (d, by_name, names[i]), d);
    }
  return g_string_free (s, FALSE);
}

/* A drop-down's items as the user reads them (translated), comma-separated. */
void
append_drop_down_items (GString *s, const char *key, GtkWidget *drop_down)
{
  GListModel *model = drop_down ? gtk_drop_down_get_model (GTK_DROP_DOWN (drop_down)) : NULL;

  g_string_append_printf (s, "%s=", key);
  for (guint i = 0; model && i < g_list_model_get_n_items (model); i++)
    {
      g_autoptr (GtkStringObject) item = g_list_model_get_item (model, i);

      g_string_append_printf (s, "%s%s", i ? "," : "", gtk_string_object_get_string (item));
    }
  g_string_append_c (s, '\n');
}
