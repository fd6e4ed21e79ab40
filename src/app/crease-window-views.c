/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The window's view and edit actions: undo and redo, the DaWF/ERI flip, brush modes, the
 * message bar, fitting and enlarging the four views; the views' photos, titles and
 * side-panel settings. */
#include "config.h"

#include <glib/gi18n.h>
#include <math.h>

#include "crease-brush-tool.h"
#include "crease-palette.h"
#include "crease-result-view.h"
#include "crease-side-panel.h"
#include "crease-window-private.h"

static void
action_undo (GtkWidget *widget, const char *name, GVariant *param)
{
  crease_document_undo (CREASE_WINDOW (widget)->doc);
}

static void
action_redo (GtkWidget *widget, const char *name, GVariant *param)
{
  crease_document_redo (CREASE_WINDOW (widget)->doc);
}

static void
action_flip (GtkWidget *widget, const char *name, GVariant *param)
{
  crease_result_view_flip (CREASE_WINDOW (widget)->result_view);
  _crease_window_show_views (CREASE_WINDOW (widget));
}

/* win.brush-mode (s: "paint", "erase", "fill"): the brush tool in that mode. */
static void
action_brush_mode (GtkWidget *widget, const char *name, GVariant *param)
{
  CreaseWindow *self = CREASE_WINDOW (widget);
  const char *mode = g_variant_get_string (param, NULL);

  crease_side_panel_set_brush_mode (self->side_panel,
                                    g_str_equal (mode, "erase") ? CREASE_BRUSH_ERASE
                                    : g_str_equal (mode, "fill") ? CREASE_BRUSH_FILL
                                    : CREASE_BRUSH_PAINT);
  g_object_set (self, "tool", "brush", NULL);
}

static void
action_dismiss (GtkWidget *widget, const char *name, GVariant *param)
{
  CreaseWindow *self = CREASE_WINDOW (widget);

  /* Dismissed, as with its close button: not said again for the same repairs. */
  crease_message_bar_hide (self->message_bar);
  self->message_kind = CREASE_MESSAGE_OTHER;
}

static void
action_fit_all (GtkWidget *widget, const char *name, GVariant *param)
{
  for (int r = 0; r < CREASE_N_ROLES; r++)
    crease_canvas_fit (CREASE_WINDOW (widget)->canvas[r]);
}

/* The timeline's row under the source expression, or, when another view is enlarged,
 * under the whole strip: in the strip's third of the width, its label and buttons left
 * the frame slider a stub. */
static void
place_timeline (CreaseWindow *self, gboolean below)
{
  GtkWidget *row = self->timeline_row, *parent = gtk_widget_get_parent (row);

  if (below == (parent == GTK_WIDGET (self->view_grid)))
    return;
  g_object_ref (row);
  if (below)
    {
      gtk_box_remove (GTK_BOX (parent), row);
      gtk_grid_attach (self->view_grid, row, 0, 2, 3, 1);
    }
  else
    {
      gtk_grid_remove (self->view_grid, row);
      gtk_box_append (GTK_BOX (self->se_column), row);
    }
  g_object_unref (row);
}

void
_crease_window_relayout (CreaseWindow *self)
{
  int big = -1, col = 0;

  for (int r = 0; r < CREASE_N_ROLES; r++)
    {
      if (g_strcmp0 (self->enlarged, _crease_window_view_names[r]) == 0)
        big = r;
      g_object_ref (self->frame[r]);
      gtk_grid_remove (self->view_grid, self->frame[r]);
    }
  /* Equal columns would give each of the strip's three views the widest one's minimum
   * (the source expression's timeline row): wider than the pane, the grid overflowed it
   * and the leftmost titles were cut off. */
  gtk_grid_set_column_homogeneous (self->view_grid, big < 0);
  for (int r = 0; r < CREASE_N_ROLES; r++)
    {
      if (big < 0)
        {
          gtk_widget_set_vexpand (self->frame[r], TRUE);
          gtk_widget_set_size_request (self->frame[r], -1, -1);
          gtk_grid_attach (self->view_grid, self->frame[r], r % 2, r / 2, 1, 1);
        }
      else if (r == big)
        {
          gtk_widget_set_vexpand (self->frame[r], TRUE);
          gtk_widget_set_size_request (self->frame[r], -1, -1);
          gtk_grid_attach (self->view_grid, self->frame[r], 0, 0, 3, 1);
        }
      else
        {
          /* The others stay reachable as a strip below. */
          gtk_widget_set_vexpand (self->frame[r], FALSE);
          gtk_widget_set_size_request (self->frame[r], -1, 150);
          gtk_grid_attach (self->view_grid, self->frame[r], col++, 1, 1, 1);
        }
      g_object_unref (self->frame[r]);
    }
  place_timeline (self, big >= 0 && big != CREASE_ROLE_SE);
}

static void
action_enlarge (GtkWidget *widget, const char *name, GVariant *param)
{
  CreaseWindow *self = CREASE_WINDOW (widget);
  const char *view = g_variant_get_string (param, NULL);
  gboolean again = g_strcmp0 (self->enlarged, view) == 0;

  g_free (self->enlarged);
  self->enlarged = g_strdup (again ? "" : view);
  _crease_window_relayout (self);
}

/* win.next-view (i: +1 or -1): the keys go to the next view, which shows it. */
static void
action_next_view (GtkWidget *widget, const char *name, GVariant *param)
{
  CreaseWindow *self = CREASE_WINDOW (widget);
  int next = (self->active_view + g_variant_get_int32 (param) + CREASE_N_ROLES) % CREASE_N_ROLES;

  gtk_widget_grab_focus (GTK_WIDGET (self->canvas[next]));
}

/* win.focus-views: the keys back to the view they went to last (after a λ is typed). */
static void
action_focus_views (GtkWidget *widget, const char *name, GVariant *param)
{
  CreaseWindow *self = CREASE_WINDOW (widget);

  gtk_widget_grab_focus (GTK_WIDGET (self->canvas[self->active_view]));
}

static void
on_view_focus (CreaseCanvas *canvas, GParamSpec *pspec, CreaseWindow *self)
{
  if (gtk_widget_has_focus (GTK_WIDGET (canvas)))
    self->active_view = GPOINTER_TO_INT (g_object_get_data (G_OBJECT (canvas), "role"));
}

static void
add_view_shortcut (GtkShortcutController *shortcuts, guint key, GdkModifierType mods, int step)
{
  GtkShortcut *shortcut = gtk_shortcut_new (gtk_keyval_trigger_new (key, mods),
                                            gtk_named_action_new ("win.next-view"));

  gtk_shortcut_set_arguments (shortcut, g_variant_new_int32 (step));
  gtk_shortcut_controller_add_shortcut (shortcuts, shortcut);
}

/* A view's title and enlarge button sit below the message bar when it covers them. */
static gboolean
on_frame_child_position (GtkOverlay *frame, GtkWidget *child, GdkRectangle *alloc,
                         CreaseWindow *self)
{
  int fw = gtk_widget_get_width (GTK_WIDGET (frame)), w, h, top = 0;
  GtkWidget *bar = GTK_WIDGET (self->message_bar);
  graphene_rect_t b;

  if (gtk_widget_get_valign (child) != GTK_ALIGN_START)
    return FALSE;
  gtk_widget_measure (child, GTK_ORIENTATION_HORIZONTAL, -1, NULL, &w, NULL, NULL);
  w = MIN (w, fw);
  gtk_widget_measure (child, GTK_ORIENTATION_VERTICAL, w, NULL, &h, NULL, NULL);
  if (crease_message_bar_get_revealed (self->message_bar)
      && gtk_widget_compute_bounds (bar, GTK_WIDGET (frame), &b)
      && b.origin.y < h && b.origin.y + b.size.height > 0)
    top = (int) ceil (b.origin.y + b.size.height);
  alloc->x = gtk_widget_get_halign (child) == GTK_ALIGN_END ? fw - w : 0;
  alloc->y = top;
  alloc->width = w;
  alloc->height = h;
  return TRUE;
}

static gboolean
place_titles (GtkWidget *widget, GdkFrameClock *clock, gpointer data)
{
  for (int r = 0; r < CREASE_N_ROLES; r++)
    gtk_widget_queue_allocate (CREASE_WINDOW (widget)->frame[r]);
  return G_SOURCE_REMOVE;
}

/* After each layout of the window: where the message bar ends now. When that moved (it
 * slides, or its text wraps anew), the views place their titles again. */
void
_crease_window_follow_bar (CreaseWindow *self)
{
  graphene_rect_t b;
  int bottom = -1;

  if (crease_message_bar_get_revealed (self->message_bar)
      && gtk_widget_compute_bounds (GTK_WIDGET (self->message_bar), GTK_WIDGET (self->view_grid), &b))
    bottom = (int) ceil (b.origin.y + b.size.height);
  if (bottom == self->follow_height)
    return;
  self->follow_height = bottom;
  /* Not during this layout, whose frame is drawn next: at the start of the next one. */
  gtk_widget_add_tick_callback (GTK_WIDGET (self), place_titles, NULL, NULL);
}

void
_crease_window_views_init (CreaseWindow *self)
{
  for (int r = 0; r < CREASE_N_ROLES; r++)
    g_signal_connect (self->frame[r], "get-child-position", G_CALLBACK (on_frame_child_position),
                      self);
  self->follow_height = -1;
  /* Before GtkWindow's own Ctrl+Tab, which moves the focus to the next widget. */
  GtkEventController *shortcuts = gtk_shortcut_controller_new ();

  gtk_event_controller_set_propagation_phase (shortcuts, GTK_PHASE_CAPTURE);
  add_view_shortcut (GTK_SHORTCUT_CONTROLLER (shortcuts), GDK_KEY_Tab, GDK_CONTROL_MASK, 1);
  add_view_shortcut (GTK_SHORTCUT_CONTROLLER (shortcuts), GDK_KEY_ISO_Left_Tab,
                     GDK_CONTROL_MASK | GDK_SHIFT_MASK, -1);
  add_view_shortcut (GTK_SHORTCUT_CONTROLLER (shortcuts), GDK_KEY_Tab,
                     GDK_CONTROL_MASK | GDK_SHIFT_MASK, -1);
  gtk_widget_add_controller (GTK_WIDGET (self), shortcuts);
  self->active_view = CREASE_ROLE_SE;
  for (int r = 0; r < CREASE_N_ROLES; r++)
    g_signal_connect (self->canvas[r], "notify::has-focus", G_CALLBACK (on_view_focus), self);
}

void
_crease_window_views_class_init (GtkWidgetClass *widget_class)
{
  gtk_widget_class_install_action (widget_class, "win.undo", NULL, action_undo);
  gtk_widget_class_install_action (widget_class, "win.redo", NULL, action_redo);
  gtk_widget_class_install_action (widget_class, "win.flip", NULL, action_flip);
  gtk_widget_class_install_action (widget_class, "win.dismiss-message", NULL, action_dismiss);
  gtk_widget_class_install_action (widget_class, "win.brush-mode", "s", action_brush_mode);
  gtk_widget_class_install_action (widget_class, "win.fit-all", NULL, action_fit_all);
  gtk_widget_class_install_action (widget_class, "win.enlarge", "s", action_enlarge);
  gtk_widget_class_install_action (widget_class, "win.next-view", "i", action_next_view);
  gtk_widget_class_install_action (widget_class, "win.focus-views", NULL, action_focus_views);

}

/* Which file has which role, from the moment it is open: the titles name the files, and
 * the two source photos trade roles with one click. */
void
_crease_window_show_roles (CreaseWindow *self)
{
  static const char *titles[3] = {
    N_("Source neutral"), N_("Source expression"), N_("Target neutral"),
  };

  for (int r = 0; r < 3; r++)
    {
      const char *path = crease_document_get_path (self->doc, r);
      g_autofree char *name = path ? g_path_get_basename (path) : NULL;
      g_autofree char *title = name ? g_strdup_printf ("%s · %s", _(titles[r]), name)
                                    : g_strdup (_(titles[r]));

      gtk_label_set_text (GTK_LABEL (self->title[r]), title);
    }
  gtk_widget_set_visible (self->swap_sources, crease_document_get_image (self->doc, 0) != NULL
                          && crease_document_get_image (self->doc, 1) != NULL);
}

void
_crease_window_update_photo_views (CreaseWindow *self)
{
  static const char *empty[3] = {
    N_("Open or drop the source neutral photo"),
    N_("Open or drop the source expression photo"),
    N_("Open or drop the target neutral photo"),
  };
  CreaseImage *tn = crease_document_get_image (self->doc, CREASE_ROLE_TN);

  for (int r = 0; r < 3; r++)
    {
      CreaseImage *image = crease_document_get_image (self->doc, r);
      g_autoptr (GdkTexture) texture = image ? crease_texture_from_photo (image) : NULL;

      crease_canvas_set_texture (self->canvas[r], texture);
      crease_canvas_set_placeholder (self->canvas[r], _(empty[r]));
    }
  /* The result lies on the target's frame. Sized from it, the view can show a reduced
   * picture (a sequence's frame) before any full-size result has come. */
  if (tn != NULL)
    crease_canvas_set_image_size (self->canvas[CREASE_ROLE_TE], tn->width, tn->height);
  if (crease_result_view_get_stale (self->result_view) == NULL)
    crease_canvas_set_placeholder (self->canvas[CREASE_ROLE_TE],
                                   _("The result appears here once three photos are open"));
  _crease_window_show_roles (self);
  /* The start page replaces the views (and the timeline under one): nothing to see there. */
  gboolean start = crease_document_get_image (self->doc, 0) == NULL
                   && crease_document_get_image (self->doc, 1) == NULL
                   && crease_document_get_image (self->doc, 2) == NULL;

  gtk_widget_set_visible (self->start_page, start);
  gtk_widget_set_visible (GTK_WIDGET (self->view_grid), !start);
  /* Its parameters and regions act on photos: nothing to set before there are any. */
  gtk_widget_set_sensitive (GTK_WIDGET (self->side_panel), !start);
}

void
_crease_window_setup_views (CreaseWindow *self)
{
  for (int r = 0; r < CREASE_N_ROLES; r++)
    {
      g_object_set_data (G_OBJECT (self->canvas[r]), "role", GINT_TO_POINTER (r));
      gtk_widget_set_name (GTK_WIDGET (self->canvas[r]), _crease_window_view_names[r]);
    }
  for (int r = 0; r < 3; r++)
    {
      GtkDropTarget *drop = gtk_drop_target_new (GDK_TYPE_FILE_LIST, GDK_ACTION_COPY);

      g_signal_connect (drop, "drop", G_CALLBACK (_crease_window_on_drop), self);
      gtk_widget_add_controller (GTK_WIDGET (self->canvas[r]), GTK_EVENT_CONTROLLER (drop));
      self->landmarks[r] = crease_landmark_tool_new (self->doc, r, self->canvas[r]);
      crease_landmark_tool_activate (self->landmarks[r]);
    }
  {
    GtkDropTarget *drop = gtk_drop_target_new (GDK_TYPE_FILE_LIST, GDK_ACTION_COPY);

    g_signal_connect (drop, "drop", G_CALLBACK (_crease_window_on_start_drop), self);
    gtk_widget_add_controller (self->start_page, GTK_EVENT_CONTROLLER (drop));
  }
  self->brush = crease_brush_tool_new (self->doc, self->canvas[CREASE_ROLE_SE]);
  self->result_view = crease_result_view_new (self->canvas[CREASE_ROLE_TE]);
}

void
_crease_window_apply_overlay (CreaseWindow *self)
{
  gboolean visible = crease_side_panel_get_overlay_visible (self->side_panel);
  gboolean on_result = crease_side_panel_get_overlay_on_result (self->side_panel);
  double opacity = crease_side_panel_get_overlay_opacity (self->side_panel);
  crease_brush_tool_set_overlay (self->brush, visible, opacity);
  /* Off by default on the result, whose wrinkles it would hide. */
  crease_result_view_set_overlay (self->result_view, visible && on_result, opacity);
  _crease_window_show_views (self);
}

void
_crease_window_apply_mirror (CreaseWindow *self)
{
  for (int r = 0; r < 3; r++)
    crease_landmark_tool_set_mirror (self->landmarks[r],
                                     crease_side_panel_get_mirror (self->side_panel));
}

void
_crease_window_apply_compare (CreaseWindow *self)
{
  CreaseMethods first, second;

  crease_side_panel_get_pair (self->side_panel, &first, &second);
  _crease_window_animation_drop (self);
  crease_result_view_set_pair (self->result_view, first, second);
  _crease_window_show_views (self);
}
