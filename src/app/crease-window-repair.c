/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The editor's side of the repairs (doc/algorithm.md §1, §3, §9): marks in the views, the
 * message that names them, and Apply Repairs (win.apply-repairs), one undo step: the photo
 * the user edited, others only once asked. */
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
    return g_strdup_printf (_("Repaired landmarks (amber): %s. Apply Repairs writes those of "
                              "the photo you edited, and asks before it moves another’s."),
                            items->str);
  return g_strdup_printf (_("The result’s landmarks were moved to keep its mesh from "
                            "folding (amber): %s."), items->str);
}

/* Amber rings on the result view at the result's repaired landmarks. */
static void
draw_result_marks (CreaseCanvas *canvas, cairo_t *cr, gpointer data)
{
  CreaseWindow *self = data;
  const CreaseResult *result = self->result;
  double size = crease_landmark_marker_scale (crease_canvas_get_transform (canvas)->scale);

  if (result == NULL || result->landmarks_te == NULL || result->repairs == NULL)
    return;
  cairo_set_line_width (cr, MAX (1.0, 1.5 * size));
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
          cairo_arc (cr, x, y, 6 * size, 0, 2 * G_PI);
          cairo_stroke (cr);
        }
    }
}

void
_crease_window_show_repairs (CreaseWindow *self, int reduction)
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
        _crease_window_hide_message (self);
      g_clear_pointer (&self->repairs_said, g_free);
      return;
    }
  crease_window_show_message (self, text, FALSE);
  if (inputs)
    crease_message_bar_set_action (self->message_bar, _("Apply Repairs"), "win.apply-repairs");
  g_free (self->repairs_said);
  self->repairs_said = g_steal_pointer (&text);
}

/* The photos whose landmarks @result's repairs would change, one bit per role. */
static guint
roles_repaired (CreaseWindow *self, const CreaseResult *result)
{
  guint roles = 0;

  for (int r = 0; r < 3; r++)
    {
      const CreaseLandmarks *now = crease_document_get_landmarks (self->doc, r);
      const CreaseLandmarks *fixed = result->landmarks_used[r];

      if (now && fixed && now->n == fixed->n && !crease_landmarks_equal (now, fixed))
        roles |= 1u << r;
    }
  return roles;
}

static gboolean
repairs_current (CreaseWindow *self)
{
  if (self->result != NULL && !self->busy && self->shown == self->submitted && self->repairs_exact)
    return TRUE;
  crease_window_show_message (self, _("The repairs are not for the landmarks as they stand "
                                      "yet: wait for the result, then apply them."), FALSE);
  return FALSE;
}

/* The repaired landmarks of the photos in @roles into the document, as one undo step. */
static void
apply_roles (CreaseWindow *self, guint roles)
{
  gboolean changed = FALSE;

  if (!repairs_current (self))
    return;
  roles &= roles_repaired (self, self->result);
  crease_document_begin_group (self->doc);
  for (int r = 0; r < 3; r++)
    if (roles & (1u << r))
      {
        g_autoptr (CreaseLandmarks) copy = crease_landmarks_copy (self->result->landmarks_used[r]);

        crease_document_set_landmarks (self->doc, r, copy);
        changed = TRUE;
      }
  crease_document_end_group (self->doc);
  if (changed)
    _crease_window_hide_message (self);
}

enum { RESPONSE_EDITED = 1 };

static void
on_apply_response (GtkDialog *dialog, int response, CreaseWindow *self)
{
  gtk_window_destroy (GTK_WINDOW (dialog));
  if (response == GTK_RESPONSE_ACCEPT)
    apply_roles (self, 7);
  else if (response == RESPONSE_EDITED && self->edited_role >= 0)
    apply_roles (self, 1u << self->edited_role);
  g_object_unref (self);
}

/* Repairs of photos the user did not edit are never applied unasked: the question lists
 * what would move where. */
static void
ask_apply (CreaseWindow *self, guint roles)
{
  g_autoptr (GString) list = g_string_new (NULL);
  GtkWidget *dialog;

  for (guint i = 0; i < self->result->repairs->len; i++)
    {
      const CreaseRepair *r = &g_array_index (self->result->repairs, CreaseRepair, i);

      if (r->image == CREASE_REPAIR_RESULT || !(roles & (1u << r->image)))
        continue;
      g_string_append (list, list->len ? "\n• " : "• ");
      describe (list, r);
    }
  dialog = gtk_message_dialog_new (GTK_WINDOW (self), GTK_DIALOG_MODAL | GTK_DIALOG_DESTROY_WITH_PARENT,
                                   GTK_MESSAGE_QUESTION, GTK_BUTTONS_NONE,
                                   _("Move landmarks of photos you did not edit?"));
  gtk_message_dialog_format_secondary_text (GTK_MESSAGE_DIALOG (dialog), "%s", list->str);
  gtk_window_set_title (GTK_WINDOW (dialog), _("Apply Repairs"));
  gtk_dialog_add_button (GTK_DIALOG (dialog), _("_Cancel"), GTK_RESPONSE_CANCEL);
  if (self->edited_role >= 0 && (roles_repaired (self, self->result) & (1u << self->edited_role)))
    {
      g_autofree char *only = g_strdup_printf (_("Only the _%s"), _(crease_role_name (self->edited_role)));

      gtk_dialog_add_button (GTK_DIALOG (dialog), only, RESPONSE_EDITED);
    }
  gtk_dialog_add_button (GTK_DIALOG (dialog), _("_Apply All"), GTK_RESPONSE_ACCEPT);
  gtk_dialog_set_default_response (GTK_DIALOG (dialog), GTK_RESPONSE_CANCEL);
  g_signal_connect (dialog, "response", G_CALLBACK (on_apply_response), g_object_ref (self));
  gtk_window_present (GTK_WINDOW (dialog));
}

/* win.apply-repairs: the repaired landmarks of the photo the user edited into the
 * document, as one undo step; those of other photos only once asked. Only from an
 * exact result of the document as it stands. */
static void
apply_repairs (GtkWidget *widget, const char *name, GVariant *param)
{
  CreaseWindow *self = CREASE_WINDOW (widget);
  guint roles, others;

  if (!repairs_current (self))
    return;
  roles = roles_repaired (self, self->result);
  others = roles & ~(self->edited_role >= 0 ? 1u << self->edited_role : 0);
  if (others != 0)
    ask_apply (self, others);
  else
    apply_roles (self, roles);
}

void
_crease_window_repair_class_init (GtkWidgetClass *widget_class)
{
  gtk_widget_class_install_action (widget_class, "win.apply-repairs", NULL, apply_repairs);
}

void
_crease_window_repair_init (CreaseWindow *self)
{
  crease_canvas_add_draw_func (self->canvas[CREASE_ROLE_TE], draw_result_marks, self);
  gtk_widget_action_set_enabled (GTK_WIDGET (self), "win.apply-repairs", FALSE);
}

void
_crease_window_repair_dispose (CreaseWindow *self)
{
  g_clear_pointer (&self->repairs_said, g_free);
}

static char *
index_list (const GArray *indices)
{
  GString *s = g_string_new (NULL);

  for (guint i = 0; indices && i < indices->len && i < 8; i++)
    g_string_append_printf (s, "%s%d", i ? ", " : "", g_array_index (indices, int, i));
  return g_string_free (s, FALSE);
}

/* Where the fold is to be mended: on the photo the user changed last when there is one
 * (the landmarks share their indices on every image), else where the core found it (a
 * fold of the result: on every input, since any of them may be the cause). */
void
_crease_window_set_folded (CreaseWindow *self, const CreaseWorkerReply *reply)
{
  gboolean folded = reply && reply->folded;
  int edited = self->edited_role;
  g_autofree char *reason = NULL;

  if (folded && edited >= 0)
    reason = g_strdup_printf (_("Your change to the %s folds the mesh here: move the red points back or undo (Ctrl+Z)"),
                              _(crease_role_name (edited)));
  else if (folded)
    reason = g_strdup_printf (_("Mesh folds here (%s): move the red points apart"),
                              _(crease_role_name (reply->folded_role)));
  for (int r = 0; r < 3; r++)
    {
      gboolean here = folded && (edited >= 0 ? r == edited
                                 : reply->folded_role == (CreaseRole) r
                                   || reply->folded_role == CREASE_ROLE_TE);

      crease_landmark_tool_set_folded (self->landmarks[r], here ? reply->folded : NULL, reason);
    }
  self->fold_shown = folded;
}

/* The message of a run that failed. A fold found on another image than the one the user
 * changed is said as the user's own action. (transfer full) */
char *
_crease_window_failure_text (CreaseWindow *self, const CreaseWorkerReply *reply)
{
  g_autofree char *where = NULL;

  if (!reply->folded || self->edited_role < 0 || reply->folded_role == (CreaseRole) self->edited_role)
    return g_strdup_printf (_("No new result: %s"), reply->error->message);
  where = index_list (reply->folded);
  return g_strdup_printf (_("No new result: your last change to the %s landmarks folds the mesh "
                            "between landmarks %s (the fold shows on the %s, whose triangles "
                            "follow the target neutral's). Move those landmarks of the %s back, "
                            "or undo the change (Ctrl+Z)."),
                          _(crease_role_name (self->edited_role)), where,
                          _(crease_role_name (reply->folded_role)),
                          _(crease_role_name (self->edited_role)));
}
