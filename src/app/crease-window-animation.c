/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The window's animation: the timeline under the source expression, and what it and
 * Export Animation animate. */
#include "config.h"

#include <glib/gi18n.h>

#include "crease-animation-dialog.h"
#include "crease-reduce.h"
#include "crease-window-private.h"

/* The timeline's frames are for the screen: a large photo's at half size, shown at its
 * size as a drag preview is. */
#define TIMELINE_FULL_SIZE 1000

gboolean
_crease_window_animation_inputs (CreaseWindow *self, CreaseInputs *out, CreaseMethods *method)
{
  const CreaseInputs *in = crease_document_get_inputs (self->doc);

  if (in->image[CREASE_ROLE_SN] == NULL || in->image[CREASE_ROLE_SE] == NULL
      || in->image[CREASE_ROLE_TN] == NULL)
    {
      crease_window_show_message (self, _("No animation yet: open the three photos first"),
                                  TRUE);
      return FALSE;
    }
  if (!_crease_window_check_inputs (self, in))
    return FALSE;
  crease_inputs_copy (in, out);
  /* Aligned: the run goes without the landmarks, as the result's does. */
  if (self->aligned)
    for (int r = 0; r < 3; r++)
      g_clear_pointer (&out->landmarks[r], crease_landmarks_free);
  *method = crease_result_view_shown_method (self->result_view);
  return TRUE;
}

static gboolean
timeline_inputs (gpointer data, CreaseTimelineRun *run)
{
  CreaseWindow *self = data;
  const CreaseImage *tn = crease_document_get_image (self->doc, CREASE_ROLE_TN);

  if (!_crease_window_animation_inputs (self, &run->inputs, &run->method))
    return FALSE;
  if (!_crease_window_sequence_fill_run (self, run))
    run->reduction = MAX (tn->width, tn->height) > TIMELINE_FULL_SIZE
                     ? crease_reduction_for (&run->inputs, 2) : 1;
  return TRUE;
}

static void
timeline_moved (gpointer data, int frame)
{
  _crease_window_sequence_moved (data, frame);
}

static void
timeline_show (gpointer data, GdkTexture *frame)
{
  CreaseWindow *self = data;

  crease_result_view_set_frame (self->result_view, frame);
}

void
_crease_window_animation_drop (CreaseWindow *self)
{
  if (self->timeline)
    crease_timeline_drop (self->timeline);
  _crease_window_sequence_update (self);
}

static void
action_export_animation (GtkWidget *widget, const char *name, GVariant *param)
{
  crease_animation_dialog_show (CREASE_WINDOW (widget));
}

void
_crease_window_animation_class_init (GtkWidgetClass *widget_class)
{
  gtk_widget_class_install_action (widget_class, "win.export-animation", NULL,
                                   action_export_animation);
  gtk_widget_class_bind_template_child (widget_class, CreaseWindow, timeline_box);
  gtk_widget_class_bind_template_child (widget_class, CreaseWindow, timeline_row);
}

void
_crease_window_animation_init (CreaseWindow *self)
{
  self->se_column = gtk_widget_get_parent (self->timeline_row);
  self->timeline = crease_timeline_new (GTK_BOX (self->timeline_box), timeline_inputs,
                                        timeline_show, timeline_moved, self);
  /* The swap button of the template ends the row. */
  gtk_box_reorder_child_after (GTK_BOX (self->timeline_box), self->swap_sources,
                               gtk_widget_get_last_child (self->timeline_box));
}

void
_crease_window_animation_dispose (CreaseWindow *self)
{
  g_clear_pointer (&self->timeline, crease_timeline_free);
}
