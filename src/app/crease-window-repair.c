/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The editor's side of the repairs (doc/algorithm.md §1, §3, §9): marks in the views, the
 * message that names them, and Apply Repairs (win.apply-repairs), one undo step. */
#include "config.h"

#include <glib/gi18n.h>

#include "crease-landmark-tool.h"
#include "crease-window-private.h"
#include "crease-window-repair.h"

/* One repair for the message: "target neutral, inner lip 61, 67 (2.1 px)". */
static void
describe (GString *out, const CreaseRepair *r)
{
  GString *list = g_string_new (NULL);

  for (int k = 0; k < r->n_landmarks; k++)
    g_string_append_printf (list, k ? ", %d" : "%d", r->landmarks[k]);
  /* TRANSLATORS: a repair: the image, the part, its landmark numbers, how far they moved */
  g_string_append_printf (out, _("%s, %s %s (%.1f px)"),
                          _(crease_repair_image_name (r->image)), _(crease_part_name (r->part)),
                          list->str, r->moved_px);
  g_string_free (list, TRUE);
}

/* The message of @result's repairs, NULL when there are none; *@inputs tells whether
 * some of them changed input landmarks (which Apply Repairs can write). */
static char *
repairs_message (const CreaseResult *result, gboolean *inputs)
{
  g_autoptr (GString) items = g_string_new (NULL);

  *inputs = FALSE;
  if (result == NULL || result->repairs == NULL || result->repairs->len == 0)
    return NULL;
  for (guint i = 0; i < result->repairs->len; i++)
    {
      const CreaseRepair *r = &g_array_index (result->repairs, CreaseRepair, i);

      if (i > 0)
        g_string_append (items, "; ");
      describe (items, r);
      *inputs |= r->image != CREASE_REPAIR_RESULT;
    }
  if (*inputs)
    return g_strdup_printf (_("Repaired landmarks (amber): %s. Apply Repairs writes them "
                              "into the photos’ landmarks."), items->str);
  return g_strdup_printf (_("The result’s landmarks were moved to keep its mesh from "
                            "folding (amber): %s."), items->str);
}

/* Amber rings on the result view at the result's repaired landmarks. */
static void
draw_result_marks (CreaseCanvas *canvas, cairo_t *cr, gpointer data)
{
  CreaseWindow *self = data;
  const CreaseResult *result = self->result;

  if (result == NULL || result->landmarks_te == NULL || result->repairs == NULL)
    return;
  cairo_set_line_width (cr, 1.5);
  cairo_set_source_rgb (cr, 1, 0.7, 0.1);
  for (guint i = 0; i < result->repairs->len; i++)
    {
      const CreaseRepair *r = &g_array_index (result->repairs, CreaseRepair, i);

      if (r->image != CREASE_REPAIR_RESULT)
        continue;
      for (int k = 0; k < r->n_landmarks; k++)
        {
          const CreasePoint *p = &result->landmarks_te->points[r->landmarks[k]];
          double x, y;

          crease_canvas_to_view (canvas, p->x, p->y, &x, &y);
          cairo_new_sub_path (cr);
          cairo_arc (cr, x, y, 6, 0, 2 * G_PI);
          cairo_stroke (cr);
        }
    }
}

void
crease_window_show_repairs (CreaseWindow *self, int reduction)
{
  const CreaseResult *result = self->result;
  g_autofree char *text = NULL;
  gboolean inputs;

  for (int r = 0; r < 3; r++)
    crease_landmark_tool_set_repaired (self->landmarks[r],
                                       result ? result->landmarks_used[r] : NULL);
  gtk_widget_queue_draw (GTK_WIDGET (self->canvas[CREASE_ROLE_TE]));
  self->repairs_exact = reduction == 1;
  text = repairs_message (result, &inputs);
  gtk_widget_action_set_enabled (GTK_WIDGET (self), "win.apply-repairs",
                                 inputs && self->repairs_exact);
  /* Said once per new set of repairs, not at every preview of a drag. */
  if (g_strcmp0 (text, self->repairs_said) == 0)
    return;
  if (text == NULL)
    {
      if (g_strcmp0 (crease_window_get_message (self), self->repairs_said) == 0)
        crease_window_hide_message (self);
      g_clear_pointer (&self->repairs_said, g_free);
      return;
    }
  crease_window_show_message (self, text, FALSE);
  if (inputs)
    {
      gtk_button_set_label (GTK_BUTTON (self->message_action), _("Apply Repairs"));
      gtk_actionable_set_action_name (GTK_ACTIONABLE (self->message_action),
                                      "win.apply-repairs");
      gtk_widget_set_visible (self->message_action, TRUE);
    }
  g_free (self->repairs_said);
  self->repairs_said = g_steal_pointer (&text);
}

/* win.apply-repairs: the repaired landmarks of every input into the document, as one
 * undo step. Only from an exact result of the document as it stands. */
static void
apply_repairs (GtkWidget *widget, const char *name, GVariant *param)
{
  CreaseWindow *self = CREASE_WINDOW (widget);
  const CreaseResult *result = self->result;
  gboolean changed = FALSE;

  if (result == NULL || self->busy || self->shown != self->submitted || !self->repairs_exact)
    {
      crease_window_show_message (self, _("The repairs are not for the landmarks as they "
                                          "stand yet: wait for the result, then apply them."),
                                  FALSE);
      return;
    }
  crease_document_begin_group (self->doc);
  for (int r = 0; r < 3; r++)
    {
      const CreaseLandmarks *now = crease_document_get_landmarks (self->doc, r);
      const CreaseLandmarks *fixed = result->landmarks_used[r];

      if (now && fixed && now->n == fixed->n && !crease_landmarks_equal (now, fixed))
        {
          g_autoptr (CreaseLandmarks) copy = crease_landmarks_copy (fixed);

          crease_document_set_landmarks (self->doc, r, copy);
          changed = TRUE;
        }
    }
  crease_document_end_group (self->doc);
  if (changed)
    crease_window_hide_message (self);
}

void
crease_window_repair_class_init (GtkWidgetClass *widget_class)
{
  gtk_widget_class_install_action (widget_class, "win.apply-repairs", NULL, apply_repairs);
}

void
crease_window_repair_init (CreaseWindow *self)
{
  crease_canvas_add_draw_func (self->canvas[CREASE_ROLE_TE], draw_result_marks, self);
  gtk_widget_action_set_enabled (GTK_WIDGET (self), "win.apply-repairs", FALSE);
}

void
crease_window_repair_dispose (CreaseWindow *self)
{
  g_clear_pointer (&self->repairs_said, g_free);
}
