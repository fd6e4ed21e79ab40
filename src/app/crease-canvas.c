/* SPDX-License-Identifier: GPL-3.0-or-later */
/* One editor view: texture under a view transform, zoom at the cursor, pan, tool hooks. */
#include "config.h"

#include <math.h>

#include "crease-canvas.h"
#include "crease-palette.h"
#include "crease-tiles.h"

typedef enum { DRAG_NONE, DRAG_PAN, DRAG_DIVIDER, DRAG_TOOL } DragKind;

typedef struct {
  CreaseCanvasDrawFunc func;
  gpointer data;
} DrawHook;

struct _CreaseCanvas {
  GtkWidget parent_instance;

  CreaseViewTransform vt;
  GdkTexture *texture;
  GdkTexture *split;
  GdkTexture *frame;          /* shown instead, with no overlay, drawings or tool */
  double split_fraction;
  GdkTexture *overlay;
  cairo_surface_t *overlay_source;    /* the caller's, written in place */
  cairo_surface_t *overlay_surface;   /* drawn: an alias of its pixels */
  double overlay_opacity;
  char *placeholder;

  const CreaseCanvasTool *tool;
  gpointer tool_data;
  GArray *draw_hooks;

  DragKind drag;
  double drag_x, drag_y;      /* where the drag started, view coordinates */
  double last_dx, last_dy;    /* the pan offset already applied */
  gboolean space_held;
  double reserve_right;       /* a strip at the right edge kept free of the picture */
  GHashTable *marks;          /* name -> graphene_rect_t drawn in the last frame */
  gboolean pointer_inside;
  double pointer_x, pointer_y;
};

G_DEFINE_FINAL_TYPE (CreaseCanvas, crease_canvas, GTK_TYPE_WIDGET)

#define ZOOM_STEP 1.25
#define DIVIDER_GRAB 8.0

static void
clear_overlay_surface (CreaseCanvas *self)
{
  /* The alias first: a frame that still holds it has it copied now, while its pixels
   * are alive. */
  g_clear_pointer (&self->overlay_surface, cairo_surface_destroy);
  g_clear_pointer (&self->overlay_source, cairo_surface_destroy);
}

static void
crease_canvas_dispose (GObject *object)
{
  CreaseCanvas *self = CREASE_CANVAS (object);

  g_clear_object (&self->texture);
  g_clear_object (&self->frame);
  g_clear_object (&self->split);
  g_clear_object (&self->overlay);
  clear_overlay_surface (self);
  G_OBJECT_CLASS (crease_canvas_parent_class)->dispose (object);
}

static void
crease_canvas_finalize (GObject *object)
{
  CreaseCanvas *self = CREASE_CANVAS (object);

  g_free (self->placeholder);
  g_array_unref (self->draw_hooks);
  g_hash_table_unref (self->marks);
  G_OBJECT_CLASS (crease_canvas_parent_class)->finalize (object);
}

static double
divider_view_x (CreaseCanvas *self)
{
  double x, y;

  crease_canvas_to_view (self, self->split_fraction * self->vt.image_width - 0.5, 0, &x, &y);
  return x;
}

/* Draws @texture (or @surface, full size) under the view transform. Image pixel (x, y) is
 * centred at (x, y), so the picture covers [-0.5, W - 0.5]; a pyramid level k pixel
 * covers 2^k image pixels. */
static void
draw_picture (CreaseCanvas *self, cairo_t *cr, GdkTexture *texture, cairo_surface_t *surface,
              double alpha)
{
  int level = 1, x = 0, y = 0, reduction = 1, px = 0, py = 0;
  GdkTexture *base = texture ? crease_texture_get_base (texture, &x, &y) : NULL;
  double s, x0, y0, x1, y1;

  /* A result of the te grid alone lies over the frame it was made on. */
  if (base != NULL)
    draw_picture (self, cr, base, NULL, alpha);
  if (crease_texture_is_tiled (texture))
    {
      crease_tiles_draw (texture, cr, &self->vt, alpha);
      return;
    }
  if (texture != NULL)
    {
      level = crease_texture_get_level_scale (texture, self->vt.scale);
      reduction = crease_texture_get_reduction (texture);
    }
  s = self->vt.scale * level;
  cairo_save (cr);
  cairo_translate (cr, self->vt.offset_x, self->vt.offset_y);
  cairo_scale (cr, self->vt.scale, self->vt.scale);
  cairo_translate (cr, x * reduction - 0.5, y * reduction - 0.5);
  cairo_scale (cr, level, level);
  /* Only what the clip shows: a photo's level 0 is made in parts. */
  cairo_clip_extents (cr, &x0, &y0, &x1, &y1);
  if (texture != NULL)
    surface = crease_texture_get_part (texture, self->vt.scale, x0, y0, x1, y1, &px, &py);
  cairo_set_source_surface (cr, surface, px, py);
  /* Zoomed far in, show the pixels as they are (landmarks are placed on them). */
  cairo_pattern_set_filter (cairo_get_source (cr), s >= 4 ? CAIRO_FILTER_NEAREST : CAIRO_FILTER_BILINEAR);
  if (alpha < 1)
    cairo_paint_with_alpha (cr, alpha);
  else
    cairo_paint (cr);
  cairo_restore (cr);
}

/* The same with texture nodes, for GPU renderers. */
static void
append_picture (CreaseCanvas *self, GtkSnapshot *snapshot, GdkTexture *texture, double alpha)
{
  int level, x, y, reduction = crease_texture_get_reduction (texture);
  GdkTexture *base = crease_texture_get_base (texture, &x, &y);
  GdkTexture *t;
  float w, h;

  if (base != NULL)
    append_picture (self, snapshot, base, alpha);
  if (crease_texture_is_tiled (texture))
    {
      crease_tiles_append (texture, snapshot, &self->vt, alpha);
      return;
    }
  t = crease_texture_get_level (texture, self->vt.scale, &level);
  w = gdk_texture_get_width (t) * level;
  h = gdk_texture_get_height (t) * level;

  gtk_snapshot_save (snapshot);
  gtk_snapshot_translate (snapshot, &GRAPHENE_POINT_INIT (self->vt.offset_x, self->vt.offset_y));
  gtk_snapshot_scale (snapshot, self->vt.scale, self->vt.scale);
  if (alpha < 1)
    gtk_snapshot_push_opacity (snapshot, alpha);
  gtk_snapshot_append_texture (snapshot, t, &GRAPHENE_RECT_INIT (x * reduction - 0.5f,
                                                                  y * reduction - 0.5f, w, h));
  if (alpha < 1)
    gtk_snapshot_pop (snapshot);
  gtk_snapshot_restore (snapshot);
}

static void
append_images (CreaseCanvas *self, GtkSnapshot *snapshot, double width, double height)
{
  if (self->frame != NULL)
    {
      append_picture (self, snapshot, self->frame, 1);
      return;
    }
  if (self->split == NULL)
    append_picture (self, snapshot, self->texture, 1);
  else
    {
      double x = divider_view_x (self);

      gtk_snapshot_push_clip (snapshot, &GRAPHENE_RECT_INIT (0, 0, MAX (x, 0), height));
      append_picture (self, snapshot, self->texture, 1);
      gtk_snapshot_pop (snapshot);
      gtk_snapshot_push_clip (snapshot, &GRAPHENE_RECT_INIT (x, 0, MAX (width - x, 0), height));
      append_picture (self, snapshot, self->split, 1);
      gtk_snapshot_pop (snapshot);
    }
  if (self->overlay != NULL && self->overlay_opacity > 0)
    append_picture (self, snapshot, self->overlay, self->overlay_opacity);
}

static void
draw_images (CreaseCanvas *self, cairo_t *cr, double height)
{
  if (self->frame != NULL)
    {
      draw_picture (self, cr, self->frame, NULL, 1);
      return;
    }
  if (self->split == NULL)
    draw_picture (self, cr, self->texture, NULL, 1);
  else
    {
      double x = divider_view_x (self);

      cairo_save (cr);
      cairo_rectangle (cr, 0, 0, x, height);
      cairo_clip (cr);
      draw_picture (self, cr, self->texture, NULL, 1);
      cairo_restore (cr);
      cairo_save (cr);
      cairo_rectangle (cr, x, 0, gtk_widget_get_width (GTK_WIDGET (self)) - x, height);
      cairo_clip (cr);
      draw_picture (self, cr, self->split, NULL, 1);
      cairo_restore (cr);
    }
  if (self->overlay_opacity > 0 && (self->overlay != NULL || self->overlay_surface != NULL))
    draw_picture (self, cr, self->overlay, self->overlay_surface, self->overlay_opacity);
}

static void
draw_divider (CreaseCanvas *self, cairo_t *cr, double height)
{
  double x = divider_view_x (self);

  cairo_set_source_rgba (cr, 1, 1, 1, 0.9);
  cairo_set_line_width (cr, 2);
  cairo_move_to (cr, x, 0);
  cairo_line_to (cr, x, height);
  cairo_stroke (cr);
  cairo_arc (cr, x, height / 2, 7, 0, 2 * G_PI);
  cairo_fill (cr);
}

static void
draw_placeholder (CreaseCanvas *self, cairo_t *cr, double width, double height)
{
  PangoLayout *layout;
  int lw, lh;

  if (self->placeholder == NULL)
    return;
  layout = gtk_widget_create_pango_layout (GTK_WIDGET (self), self->placeholder);
  /* A reason may be a sentence or two: wrapped, centred. */
  pango_layout_set_width (layout, (int) MAX (1, width - 32) * PANGO_SCALE);
  pango_layout_set_wrap (layout, PANGO_WRAP_WORD_CHAR);
  pango_layout_set_alignment (layout, PANGO_ALIGN_CENTER);
  pango_layout_get_pixel_size (layout, &lw, &lh);
  cairo_set_source_rgba (cr, 1, 1, 1, 0.7);
  cairo_move_to (cr, 16, (height - lh) / 2);
  pango_cairo_show_layout (cr, layout);
  g_object_unref (layout);
}

/* The zoom level, bottom right: screen pixels per image pixel, as a percentage. */
static void
draw_zoom_level (CreaseCanvas *self, cairo_t *cr, double width, double height)
{
  g_autofree char *text = g_strdup_printf ("%.0f %%", 100 * self->vt.scale);
  PangoLayout *layout = gtk_widget_create_pango_layout (GTK_WIDGET (self), text);
  int w, h;

  pango_layout_get_pixel_size (layout, &w, &h);
  cairo_set_source_rgba (cr, 0, 0, 0, 0.55);
  cairo_rectangle (cr, width - w - 12, height - h - 4, w + 12, h + 4);
  crease_canvas_mark (self, "zoom", width - w - 12, height - h - 4, w + 12, h + 4);
  cairo_fill (cr);
  cairo_set_source_rgb (cr, 1, 1, 1);
  cairo_move_to (cr, width - w - 6, height - h - 2);
  pango_cairo_show_layout (cr, layout);
  g_object_unref (layout);
}

/* Where the picture shows: the image's rectangle within the view, less the reserved strip. */
static void
mark_picture (CreaseCanvas *self, double width, double height)
{
  double x0, y0, x1, y1;

  crease_canvas_to_view (self, -0.5, -0.5, &x0, &y0);
  crease_canvas_to_view (self, self->vt.image_width - 0.5, self->vt.image_height - 0.5, &x1, &y1);
  x0 = MAX (x0, 0);
  y0 = MAX (y0, 0);
  x1 = MIN (x1, width - self->reserve_right);
  y1 = MIN (y1, height);
  if (x1 > x0 && y1 > y0)
    crease_canvas_mark (self, "picture", x0, y0, x1 - x0, y1 - y0);
}

/* The view the keys go to (Ctrl+Tab moves them on): a 3 px accent frame inside its edge. */
static void
draw_focus (cairo_t *cr, double width, double height)
{
  cairo_set_source_rgb (cr, 0.21, 0.52, 0.89);
  cairo_set_line_width (cr, 3);
  cairo_rectangle (cr, 1.5, 1.5, width - 3, height - 3);
  cairo_stroke (cr);
}

/* Whether the pictures are texture nodes: on a GPU renderer, but not zoomed far in, where
 * they show their pixels as they are (draw_picture), which GTK 4.8's texture nodes cannot:
 * the GL renderer always filters them linearly, and blurred the pixels at 800 %. */
static gboolean
pictures_on_gpu (CreaseCanvas *self, GtkWidget *widget)
{
  GskRenderer *renderer = gtk_native_get_renderer (gtk_widget_get_native (widget));

  return renderer != NULL && !GSK_IS_CAIRO_RENDERER (renderer) && self->vt.scale < 4;
}

static void
crease_canvas_snapshot (GtkWidget *widget, GtkSnapshot *snapshot)
{
  CreaseCanvas *self = CREASE_CANVAS (widget);
  double width = gtk_widget_get_width (widget), height = gtk_widget_get_height (widget);
  graphene_rect_t bounds = GRAPHENE_RECT_INIT (0, 0, width, height);
  gboolean gpu = pictures_on_gpu (self, widget);
  gboolean images = self->texture != NULL && self->vt.image_width > 0;
  cairo_t *cr;

  g_hash_table_remove_all (self->marks);
  gtk_snapshot_push_clip (snapshot, &bounds);
  if (gpu)
    {
      gtk_snapshot_append_color (snapshot, &(GdkRGBA) { 0.12, 0.12, 0.13, 1 }, &bounds);
      if (images)
        {
          gtk_snapshot_push_clip (snapshot, &GRAPHENE_RECT_INIT (0, 0, width - self->reserve_right,
                                                                 height));
          append_images (self, snapshot, width, height);
          gtk_snapshot_pop (snapshot);
        }
    }
  /* With GSK's cairo renderer (no GPU, as under Xvfb) a texture node is converted to a
   * surface on every frame; one cairo node is kept by GTK until this view redraws. The
   * brush's map changes under the pointer and is drawn here either way. */
  cr = gtk_snapshot_append_cairo (snapshot, &bounds);
  if (!gpu)
    {
      cairo_set_source_rgb (cr, 0.12, 0.12, 0.13);
      cairo_paint (cr);
      if (images)
        {
          cairo_save (cr);
          cairo_rectangle (cr, 0, 0, width - self->reserve_right, height);
          cairo_clip (cr);
          draw_images (self, cr, height);
          cairo_restore (cr);
        }
    }
  else if (images && self->frame == NULL && self->overlay_surface != NULL
           && self->overlay_opacity > 0)
    draw_picture (self, cr, NULL, self->overlay_surface, self->overlay_opacity);
  if (images)
    mark_picture (self, width, height);
  if (self->texture == NULL)
    draw_placeholder (self, cr, width, height);
  if (self->texture != NULL && self->split != NULL)
    draw_divider (self, cr, height);
  for (guint i = 0; self->frame == NULL && i < self->draw_hooks->len; i++)
    {
      DrawHook *hook = &g_array_index (self->draw_hooks, DrawHook, i);

      cairo_save (cr);
      hook->func (self, cr, hook->data);
      cairo_restore (cr);
    }
  if (images)
    draw_zoom_level (self, cr, width, height);
  if (gtk_widget_has_focus (widget))
    draw_focus (cr, width, height);
  cairo_destroy (cr);
  gtk_snapshot_pop (snapshot);
}

static void
crease_canvas_size_allocate (GtkWidget *widget, int width, int height, int baseline)
{
  CreaseCanvas *self = CREASE_CANVAS (widget);

  crease_view_transform_set_view_size (&self->vt, MAX (1, width - self->reserve_right), height);
}

static void
crease_canvas_measure (GtkWidget *widget, GtkOrientation orientation, int for_size,
                       int *minimum, int *natural, int *minimum_baseline, int *natural_baseline)
{
  *minimum = 64;
  *natural = 320;
}

/* --- Pointer --- */

static void
on_drag_begin (GtkGestureDrag *gesture, double x, double y, CreaseCanvas *self)
{
  guint button = gtk_gesture_single_get_current_button (GTK_GESTURE_SINGLE (gesture));
  GdkModifierType state = gtk_event_controller_get_current_event_state (GTK_EVENT_CONTROLLER (gesture));

  gtk_widget_grab_focus (GTK_WIDGET (self));
  self->drag_x = x;
  self->drag_y = y;
  self->last_dx = self->last_dy = 0;
  if (button == GDK_BUTTON_MIDDLE || (button == GDK_BUTTON_PRIMARY && self->space_held))
    self->drag = DRAG_PAN;
  else if (button == GDK_BUTTON_PRIMARY && self->split && self->texture
           && fabs (x - divider_view_x (self)) < DIVIDER_GRAB)
    self->drag = DRAG_DIVIDER;
  else if (button == GDK_BUTTON_PRIMARY && self->tool && self->tool->press
           && self->frame == NULL)
    {
      self->drag = DRAG_TOOL;
      self->tool->press (self->tool_data, self, x, y, state);
    }
  else
    {
      self->drag = DRAG_NONE;
      gtk_gesture_set_state (GTK_GESTURE (gesture), GTK_EVENT_SEQUENCE_DENIED);
      return;
    }
  gtk_gesture_set_state (GTK_GESTURE (gesture), GTK_EVENT_SEQUENCE_CLAIMED);
}

static void
on_drag_update (GtkGestureDrag *gesture, double dx, double dy, CreaseCanvas *self)
{
  GdkModifierType state = gtk_event_controller_get_current_event_state (GTK_EVENT_CONTROLLER (gesture));
  double x = self->drag_x + dx, y = self->drag_y + dy;

  switch (self->drag)
    {
    case DRAG_PAN:
      crease_view_transform_pan (&self->vt, dx - self->last_dx, dy - self->last_dy);
      self->last_dx = dx;
      self->last_dy = dy;
      gtk_widget_queue_draw (GTK_WIDGET (self));
      break;
    case DRAG_DIVIDER:
      {
        double ix, iy;

        crease_canvas_to_image (self, x, y, &ix, &iy);
        if (self->vt.image_width > 0)
          self->split_fraction = CLAMP ((ix + 0.5) / self->vt.image_width, 0.0, 1.0);
        gtk_widget_queue_draw (GTK_WIDGET (self));
      }
      break;
    case DRAG_TOOL:
      if (self->tool->drag)
        self->tool->drag (self->tool_data, self, x, y, state);
      break;
    case DRAG_NONE:
    default:
      break;
    }
  self->pointer_x = x;
  self->pointer_y = y;
}

static void
on_drag_end (GtkGestureDrag *gesture, double dx, double dy, CreaseCanvas *self)
{
  GdkModifierType state = gtk_event_controller_get_current_event_state (GTK_EVENT_CONTROLLER (gesture));

  if (self->drag == DRAG_TOOL && self->tool->release)
    self->tool->release (self->tool_data, self, self->drag_x + dx, self->drag_y + dy, state);
  self->drag = DRAG_NONE;
}

static void
on_drag_cancel (GtkGesture *gesture, GdkEventSequence *sequence, CreaseCanvas *self)
{
  if (self->drag == DRAG_TOOL && self->tool->release)
    self->tool->release (self->tool_data, self, self->pointer_x, self->pointer_y, 0);
  self->drag = DRAG_NONE;
}

static void
on_motion (GtkEventControllerMotion *controller, double x, double y, CreaseCanvas *self)
{
  self->pointer_inside = TRUE;
  self->pointer_x = x;
  self->pointer_y = y;
  if (self->drag == DRAG_NONE && self->tool && self->tool->motion)
    self->tool->motion (self->tool_data, self, x, y);
}

static void
on_enter (GtkEventControllerMotion *controller, double x, double y, CreaseCanvas *self)
{
  /* Keys (zoom, nudge, brush size) go to the view under the pointer. */
  if (!gtk_widget_has_focus (GTK_WIDGET (self)))
    {
      GtkRoot *root = gtk_widget_get_root (GTK_WIDGET (self));
      GtkWidget *focus = root ? gtk_root_get_focus (root) : NULL;

      /* A number typed in the side panel (λ) is committed as the focus leaves it; a
       * name being typed keeps the keys. */
      if (focus == NULL || !GTK_IS_EDITABLE (focus)
          || gtk_widget_get_ancestor (focus, GTK_TYPE_SPIN_BUTTON) != NULL)
        gtk_widget_grab_focus (GTK_WIDGET (self));
    }
  on_motion (controller, x, y, self);
}

static void
on_leave (GtkEventControllerMotion *controller, CreaseCanvas *self)
{
  self->pointer_inside = FALSE;
  if (self->tool && self->tool->leave)
    self->tool->leave (self->tool_data, self);
}

static gboolean
on_scroll (GtkEventControllerScroll *controller, double dx, double dy, CreaseCanvas *self)
{
  double x = self->pointer_inside ? self->pointer_x : gtk_widget_get_width (GTK_WIDGET (self)) / 2.0;
  double y = self->pointer_inside ? self->pointer_y : gtk_widget_get_height (GTK_WIDGET (self)) / 2.0;

  if (dy == 0)
    return FALSE;
  /* Wheel and Ctrl+wheel both zoom at the cursor; panning is the middle button. */
  crease_view_transform_zoom_at (&self->vt, pow (ZOOM_STEP, -dy), x, y);
  gtk_widget_queue_draw (GTK_WIDGET (self));
  return TRUE;
}

static gboolean
on_key_pressed (GtkEventControllerKey *controller, guint keyval, guint keycode,
                GdkModifierType state, CreaseCanvas *self)
{
  /* Ctrl and Alt keys are the window's (Alt+1: the DaWF result). */
  if (state & (GDK_CONTROL_MASK | GDK_ALT_MASK))
    return self->tool && self->tool->key && self->tool->key (self->tool_data, self, keyval, state);
  /* The keyboard brush paints with Space; else Space held pans. */
  if (keyval == GDK_KEY_space && self->tool && self->tool->key
      && self->tool->key (self->tool_data, self, keyval, state))
    return TRUE;
  switch (keyval)
    {
    case GDK_KEY_space:
      self->space_held = TRUE;
      return TRUE;
    case GDK_KEY_plus:
    case GDK_KEY_equal:
    case GDK_KEY_KP_Add:
      crease_canvas_zoom (self, ZOOM_STEP);
      return TRUE;
    case GDK_KEY_minus:
    case GDK_KEY_KP_Subtract:
      crease_canvas_zoom (self, 1 / ZOOM_STEP);
      return TRUE;
    case GDK_KEY_0:
    case GDK_KEY_KP_0:
      crease_canvas_fit (self);
      return TRUE;
    case GDK_KEY_1:
    case GDK_KEY_KP_1:
      crease_canvas_one_to_one (self);
      return TRUE;
    default:
      break;
    }
  if (self->tool && self->tool->key && self->frame == NULL)
    return self->tool->key (self->tool_data, self, keyval, state);
  return FALSE;
}

static void
on_key_released (GtkEventControllerKey *controller, guint keyval, guint keycode,
                 GdkModifierType state, CreaseCanvas *self)
{
  if (keyval == GDK_KEY_space)
    self->space_held = FALSE;
}

static void
crease_canvas_class_init (CreaseCanvasClass *klass)
{
  GObjectClass *object_class = G_OBJECT_CLASS (klass);
  GtkWidgetClass *widget_class = GTK_WIDGET_CLASS (klass);

  object_class->dispose = crease_canvas_dispose;
  object_class->finalize = crease_canvas_finalize;
  widget_class->snapshot = crease_canvas_snapshot;
  widget_class->size_allocate = crease_canvas_size_allocate;
  widget_class->measure = crease_canvas_measure;
  gtk_widget_class_set_css_name (widget_class, "creasecanvas");
}

static void
crease_canvas_init (CreaseCanvas *self)
{
  GtkGesture *drag;
  GtkEventController *controller;

  crease_view_transform_init (&self->vt);
  self->split_fraction = 0.5;
  self->overlay_opacity = 0.5;
  self->draw_hooks = g_array_new (FALSE, FALSE, sizeof (DrawHook));
  self->marks = g_hash_table_new_full (g_str_hash, g_str_equal, g_free, g_free);
  gtk_widget_set_focusable (GTK_WIDGET (self), TRUE);
  gtk_widget_set_overflow (GTK_WIDGET (self), GTK_OVERFLOW_HIDDEN);
  gtk_widget_set_hexpand (GTK_WIDGET (self), TRUE);
  gtk_widget_set_vexpand (GTK_WIDGET (self), TRUE);

  drag = gtk_gesture_drag_new ();
  gtk_gesture_single_set_button (GTK_GESTURE_SINGLE (drag), 0);
  g_signal_connect (drag, "drag-begin", G_CALLBACK (on_drag_begin), self);
  g_signal_connect (drag, "drag-update", G_CALLBACK (on_drag_update), self);
  g_signal_connect (drag, "drag-end", G_CALLBACK (on_drag_end), self);
  g_signal_connect (drag, "cancel", G_CALLBACK (on_drag_cancel), self);
  gtk_widget_add_controller (GTK_WIDGET (self), GTK_EVENT_CONTROLLER (drag));

  controller = gtk_event_controller_motion_new ();
  g_signal_connect (controller, "enter", G_CALLBACK (on_enter), self);
  g_signal_connect (controller, "motion", G_CALLBACK (on_motion), self);
  g_signal_connect (controller, "leave", G_CALLBACK (on_leave), self);
  gtk_widget_add_controller (GTK_WIDGET (self), controller);

  controller = gtk_event_controller_scroll_new (GTK_EVENT_CONTROLLER_SCROLL_VERTICAL);
  g_signal_connect (controller, "scroll", G_CALLBACK (on_scroll), self);
  gtk_widget_add_controller (GTK_WIDGET (self), controller);

  controller = gtk_event_controller_focus_new ();
  g_signal_connect_swapped (controller, "enter", G_CALLBACK (gtk_widget_queue_draw), self);
  g_signal_connect_swapped (controller, "leave", G_CALLBACK (gtk_widget_queue_draw), self);
  gtk_widget_add_controller (GTK_WIDGET (self), controller);

  controller = gtk_event_controller_key_new ();
  g_signal_connect (controller, "key-pressed", G_CALLBACK (on_key_pressed), self);
  g_signal_connect (controller, "key-released", G_CALLBACK (on_key_released), self);
  gtk_widget_add_controller (GTK_WIDGET (self), controller);
}

GtkWidget *
crease_canvas_new (void)
{
  return g_object_new (CREASE_TYPE_CANVAS, NULL);
}

void
crease_canvas_set_texture (CreaseCanvas *self, GdkTexture *texture)
{
  g_return_if_fail (CREASE_IS_CANVAS (self));

  g_set_object (&self->texture, texture);
  /* A reduced preview is shown on the image it previews: the size stays. */
  if (texture != NULL && crease_texture_get_reduction (texture) == 1)
    crease_canvas_set_image_size (self, crease_texture_get_frame_width (texture),
                                  crease_texture_get_frame_height (texture));
  gtk_widget_queue_draw (GTK_WIDGET (self));
}

void
crease_canvas_set_image_size (CreaseCanvas *self, int width, int height)
{
  g_return_if_fail (CREASE_IS_CANVAS (self));

  if (width == self->vt.image_width && height == self->vt.image_height)
    return;
  crease_view_transform_set_image_size (&self->vt, width, height);
  gtk_widget_queue_draw (GTK_WIDGET (self));
}

void
crease_canvas_set_frame (CreaseCanvas *self, GdkTexture *frame)
{
  g_return_if_fail (CREASE_IS_CANVAS (self));

  if (self->frame == frame)
    return;
  g_set_object (&self->frame, frame);
  gtk_widget_queue_draw (GTK_WIDGET (self));
}

void
crease_canvas_set_split (CreaseCanvas *self, GdkTexture *right)
{
  g_return_if_fail (CREASE_IS_CANVAS (self));

  g_set_object (&self->split, right);
  gtk_widget_queue_draw (GTK_WIDGET (self));
}

double
crease_canvas_get_split_fraction (CreaseCanvas *self)
{
  g_return_val_if_fail (CREASE_IS_CANVAS (self), 0.5);
  return self->split_fraction;
}

void
crease_canvas_set_overlay (CreaseCanvas *self, GdkTexture *overlay, double opacity)
{
  g_return_if_fail (CREASE_IS_CANVAS (self));

  g_set_object (&self->overlay, overlay);
  clear_overlay_surface (self);
  self->overlay_opacity = opacity;
  gtk_widget_queue_draw (GTK_WIDGET (self));
}

/* A surface over the pixels of @surface (an ARGB32 image surface), drawn instead of it.
 * GTK's cairo node records what is drawn, and a recording takes a copy-on-write snapshot
 * of each source surface: as long as the last frame is kept, writing into the source
 * (cairo_surface_flush) would copy all of it first, 48 MB for a 12 MP map at every dab.
 * Nothing writes through the alias, so it is never copied; a kept frame shows its pixels
 * as they are when it is drawn again. */
static cairo_surface_t *
alias_surface (cairo_surface_t *surface)
{
  static const cairo_user_data_key_t source_key;
  cairo_surface_t *alias;
  double dx, dy;

  cairo_surface_flush (surface);
  alias = cairo_image_surface_create_for_data (cairo_image_surface_get_data (surface),
                                               cairo_image_surface_get_format (surface),
                                               cairo_image_surface_get_width (surface),
                                               cairo_image_surface_get_height (surface),
                                               cairo_image_surface_get_stride (surface));
  /* Its place in the frame (the brush's map covers only what is painted). */
  cairo_surface_get_device_offset (surface, &dx, &dy);
  cairo_surface_set_device_offset (alias, dx, dy);
  cairo_surface_set_user_data (alias, &source_key, cairo_surface_reference (surface),
                               (cairo_destroy_func_t) cairo_surface_destroy);
  return alias;
}

void
crease_canvas_set_overlay_surface (CreaseCanvas *self, cairo_surface_t *surface, double opacity)
{
  g_return_if_fail (CREASE_IS_CANVAS (self));

  g_clear_object (&self->overlay);
  if (surface != self->overlay_source)
    {
      clear_overlay_surface (self);
      if (surface != NULL)
        {
          self->overlay_source = cairo_surface_reference (surface);
          self->overlay_surface = alias_surface (surface);
        }
    }
  self->overlay_opacity = opacity;
  gtk_widget_queue_draw (GTK_WIDGET (self));
}

void
crease_canvas_set_placeholder (CreaseCanvas *self, const char *text)
{
  g_return_if_fail (CREASE_IS_CANVAS (self));

  g_free (self->placeholder);
  self->placeholder = g_strdup (text);
  gtk_widget_queue_draw (GTK_WIDGET (self));
}

void
crease_canvas_set_tool (CreaseCanvas *self, const CreaseCanvasTool *tool, gpointer data)
{
  g_return_if_fail (CREASE_IS_CANVAS (self));

  if (self->drag == DRAG_TOOL && self->tool && self->tool->release)
    self->tool->release (self->tool_data, self, self->pointer_x, self->pointer_y, 0);
  if (self->drag == DRAG_TOOL)
    self->drag = DRAG_NONE;
  if (self->tool && self->tool->leave)
    self->tool->leave (self->tool_data, self);
  self->tool = tool;
  self->tool_data = data;
  gtk_widget_queue_draw (GTK_WIDGET (self));
}

void
crease_canvas_add_draw_func (CreaseCanvas *self, CreaseCanvasDrawFunc func, gpointer data)
{
  DrawHook hook = { func, data };

  g_return_if_fail (CREASE_IS_CANVAS (self));
  g_array_append_val (self->draw_hooks, hook);
}

const CreaseViewTransform *
crease_canvas_get_transform (CreaseCanvas *self)
{
  g_return_val_if_fail (CREASE_IS_CANVAS (self), NULL);
  return &self->vt;
}

void
crease_canvas_to_image (CreaseCanvas *self, double x, double y, double *ix, double *iy)
{
  crease_view_transform_to_image (&self->vt, x, y, ix, iy);
}

void
crease_canvas_to_view (CreaseCanvas *self, double ix, double iy, double *x, double *y)
{
  crease_view_transform_to_view (&self->vt, ix, iy, x, y);
}

gboolean
crease_canvas_get_pointer (CreaseCanvas *self, double *x, double *y)
{
  g_return_val_if_fail (CREASE_IS_CANVAS (self), FALSE);

  *x = self->pointer_x;
  *y = self->pointer_y;
  return self->pointer_inside || self->drag != DRAG_NONE;
}

void
crease_canvas_zoom (CreaseCanvas *self, double factor)
{
  double x, y;

  g_return_if_fail (CREASE_IS_CANVAS (self));

  if (!crease_canvas_get_pointer (self, &x, &y))
    {
      x = gtk_widget_get_width (GTK_WIDGET (self)) / 2.0;
      y = gtk_widget_get_height (GTK_WIDGET (self)) / 2.0;
    }
  crease_view_transform_zoom_at (&self->vt, factor, x, y);
  gtk_widget_queue_draw (GTK_WIDGET (self));
}

void
crease_canvas_fit (CreaseCanvas *self)
{
  g_return_if_fail (CREASE_IS_CANVAS (self));
  crease_view_transform_fit (&self->vt);
  gtk_widget_queue_draw (GTK_WIDGET (self));
}

void
crease_canvas_one_to_one (CreaseCanvas *self)
{
  double x, y;

  g_return_if_fail (CREASE_IS_CANVAS (self));
  /* The image point under the pointer stays under it (else the view's centre). */
  if (crease_canvas_get_pointer (self, &x, &y) && self->vt.scale > 0)
    crease_view_transform_zoom_at (&self->vt, 1 / self->vt.scale, x, y);
  else
    crease_view_transform_one_to_one (&self->vt);
  gtk_widget_queue_draw (GTK_WIDGET (self));
}

void
crease_canvas_set_reserve_right (CreaseCanvas *self, double width)
{
  g_return_if_fail (CREASE_IS_CANVAS (self));

  if (self->reserve_right == width)
    return;
  self->reserve_right = width;
  crease_view_transform_set_view_size (&self->vt,
                                       MAX (1, gtk_widget_get_width (GTK_WIDGET (self)) - width),
                                       gtk_widget_get_height (GTK_WIDGET (self)));
  gtk_widget_queue_draw (GTK_WIDGET (self));
}

double
crease_canvas_get_reserve_right (CreaseCanvas *self)
{
  g_return_val_if_fail (CREASE_IS_CANVAS (self), 0);
  return self->reserve_right;
}

void
crease_canvas_mark (CreaseCanvas *self, const char *name, double x, double y, double width,
                    double height)
{
  graphene_rect_t *r = g_new (graphene_rect_t, 1);

  graphene_rect_init (r, x, y, width, height);
  g_hash_table_replace (self->marks, g_strdup (name), r);
}

gboolean
crease_canvas_get_mark (CreaseCanvas *self, const char *name, graphene_rect_t *rect)
{
  const graphene_rect_t *r = g_hash_table_lookup (self->marks, name);

  if (r != NULL)
    *rect = *r;
  return r != NULL;
}
