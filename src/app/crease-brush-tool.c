/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The region brush: strokes into the image-space region map, fill, overlay texture. */
#include "config.h"

#include <math.h>

#include "crease-brush-tool.h"
#include "crease-palette.h"

struct _CreaseBrushTool {
  CreaseDocument *doc;
  CreaseCanvas *canvas;
  gulong painted_id;
  gulong changed_id;

  int region;
  CreaseBrushMode mode;
  double radius;
  gboolean visible;
  double opacity;
  void (*radius_notify) (double, gpointer);
  gpointer radius_data;

  gboolean active;
  gboolean painting;
  CreasePoint last;
  /* The keyboard brush: arrows move it, Space paints; the pointer's motion ends it. */
  gboolean keyed;
  CreasePoint key_at;             /* image coordinates */
  CreasePoint pointer;            /* the pointer's last position, view coordinates */

  /* The overlay in image space, like gtk-demo's paint.c keeps its surface: updated only
   * where painted, drawn by the canvas under its view transform. It covers only the
   * painted part of the frame (its device offset places it), grown as the brush
   * reaches out: at 12 MP a whole-frame surface was 48 MB. */
  cairo_surface_t *surface;
  CreaseRect box;                 /* the surface's place in the frame */
  gboolean has_map;               /* the map (of map_width × map_height) it was made for */
  int map_width, map_height;
};

/* Growth in steps of this many pixels, so that a stroke going out grows it seldom. */
#define GROW_STEP 64

static void
show (CreaseBrushTool *self)
{
  crease_canvas_set_overlay_surface (self->canvas, self->visible ? self->surface : NULL,
                                     self->opacity);
}

/* A surface over @box (in frame coordinates, its device offset), with what the last one
 * showed. */
static void
place (CreaseBrushTool *self, const CreaseRect *box)
{
  cairo_surface_t *surface = cairo_image_surface_create (CAIRO_FORMAT_ARGB32, box->width,
                                                         box->height);

  cairo_surface_set_device_offset (surface, -box->x, -box->y);
  if (self->surface != NULL)
    {
      cairo_t *cr = cairo_create (surface);

      cairo_set_source_surface (cr, self->surface, 0, 0);
      cairo_set_operator (cr, CAIRO_OPERATOR_SOURCE);
      cairo_paint (cr);
      cairo_destroy (cr);
      cairo_surface_destroy (self->surface);
    }
  self->surface = surface;
  self->box = *box;
}

/* Grows the surface to cover (@x, @y, @w, @h), in GROW_STEP steps inside the map. */
static void
cover (CreaseBrushTool *self, int x, int y, int w, int h)
{
  const CreaseRect *b = &self->box;
  int x0 = x, y0 = y, x1 = x + w, y1 = y + h;

  if (self->surface != NULL && x0 >= b->x && y0 >= b->y && x1 <= b->x + b->width
      && y1 <= b->y + b->height)
    return;
  if (self->surface != NULL)
    {
      x0 = MIN (x0, b->x), y0 = MIN (y0, b->y);
      x1 = MAX (x1, b->x + b->width), y1 = MAX (y1, b->y + b->height);
    }
  x0 = MAX (0, x0 / GROW_STEP * GROW_STEP);
  y0 = MAX (0, y0 / GROW_STEP * GROW_STEP);
  x1 = MIN (self->map_width, (x1 + GROW_STEP - 1) / GROW_STEP * GROW_STEP);
  y1 = MIN (self->map_height, (y1 + GROW_STEP - 1) / GROW_STEP * GROW_STEP);
  place (self, &(CreaseRect) { x0, y0, x1 - x0, y1 - y0 });
}

static void
rebuild (CreaseBrushTool *self)
{
  const CreaseLabels *labels = crease_document_get_labels (self->doc);
  CreaseRect box;

  g_clear_pointer (&self->surface, cairo_surface_destroy);
  self->has_map = labels != NULL;
  self->map_width = labels ? labels->width : 0;
  self->map_height = labels ? labels->height : 0;
  if (labels != NULL && crease_labels_bounds (labels, &box))
    {
      cover (self, box.x, box.y, box.width, box.height);
      crease_labels_paint_surface (labels, self->surface, self->box.x, self->box.y,
                                   self->box.width, self->box.height);
    }
  show (self);
}

static gboolean
matches (CreaseBrushTool *self, const CreaseLabels *labels)
{
  return labels != NULL && self->has_map && labels->width == self->map_width
         && labels->height == self->map_height;
}

static void
on_painted (CreaseDocument *doc, int x, int y, int w, int h, CreaseBrushTool *self)
{
  const CreaseLabels *labels = crease_document_get_labels (doc);
  cairo_surface_t *before = self->surface;

  if (!matches (self, labels))
    {
      rebuild (self);
      return;
    }
  if (w <= 0 || h <= 0)
    return;
  cover (self, x, y, w, h);
  crease_labels_paint_surface (labels, self->surface, x, y, w, h);
  if (self->surface != before)
    show (self);
  gtk_widget_queue_draw (GTK_WIDGET (self->canvas));
}

static void
on_changed (CreaseDocument *doc, guint what, CreaseBrushTool *self)
{
  const CreaseLabels *labels = crease_document_get_labels (doc);

  /* Painting arrives through labels-painted; a new photo or map needs a rebuild. */
  if ((what & CREASE_CHANGE_PHOTO) || (labels != NULL) != self->has_map
      || (labels != NULL && !matches (self, labels)))
    rebuild (self);
}

static guint8
value (CreaseBrushTool *self)
{
  return self->mode == CREASE_BRUSH_ERASE ? 0 : (guint8) self->region;
}

static void
tool_press (gpointer data, CreaseCanvas *canvas, double x, double y, GdkModifierType state)
{
  CreaseBrushTool *self = data;
  CreasePoint p;

  crease_canvas_to_image (canvas, x, y, &p.x, &p.y);
  if (self->mode == CREASE_BRUSH_FILL)
    {
      crease_document_fill (self->doc, (int) lround (p.x), (int) lround (p.y), value (self));
      return;
    }
  self->painting = TRUE;
  self->last = p;
  crease_document_begin_group (self->doc);
  crease_document_paint (self->doc, p, p, self->radius, value (self));
}

static void
tool_drag (gpointer data, CreaseCanvas *canvas, double x, double y, GdkModifierType state)
{
  CreaseBrushTool *self = data;
  CreasePoint p;

  crease_canvas_to_image (canvas, x, y, &p.x, &p.y);
  if (self->painting)
    {
      crease_document_paint (self->doc, self->last, p, self->radius, value (self));
      self->last = p;
    }
  gtk_widget_queue_draw (GTK_WIDGET (canvas));
}

static void
tool_release (gpointer data, CreaseCanvas *canvas, double x, double y, GdkModifierType state)
{
  CreaseBrushTool *self = data;

  if (!self->painting)
    return;
  self->painting = FALSE;
  crease_document_end_group (self->doc);
}

static void
tool_motion (gpointer data, CreaseCanvas *canvas, double x, double y)
{
  CreaseBrushTool *self = data;

  /* GTK repeats the pointer's position after a relayout: only a real move ends it. */
  if (fabs (x - self->pointer.x) >= 1 || fabs (y - self->pointer.y) >= 1)
    self->keyed = FALSE;
  self->pointer = (CreasePoint) { x, y };
  gtk_widget_queue_draw (GTK_WIDGET (canvas));
}

/* The keyboard brush starts where the pointer is, else at the view's centre. */
static void
start_keyed (CreaseBrushTool *self, CreaseCanvas *canvas)
{
  double x, y;

  if (self->keyed)
    return;
  if (crease_canvas_get_pointer (canvas, &x, &y))
    self->pointer = (CreasePoint) { x, y };
  else
    {
      x = gtk_widget_get_width (GTK_WIDGET (canvas)) / 2.0;
      y = gtk_widget_get_height (GTK_WIDGET (canvas)) / 2.0;
    }
  crease_canvas_to_image (canvas, x, y, &self->key_at.x, &self->key_at.y);
  self->keyed = TRUE;
}

/* One undo step: a dab (@from == @to) or a straight line. */
static void
paint_keyed (CreaseBrushTool *self, CreasePoint from, CreasePoint to)
{
  crease_document_begin_group (self->doc);
  crease_document_paint (self->doc, from, to, self->radius, value (self));
  crease_document_end_group (self->doc);
}

/* Arrows move the brush by half its radius (at least one pixel); with Shift they paint
 * the line they move along; Space paints a dab where it is. */
static gboolean
key_brush (CreaseBrushTool *self, CreaseCanvas *canvas, guint keyval, GdkModifierType state)
{
  double step = MAX (1.0, round (self->radius / 2));
  const CreaseViewTransform *vt = crease_canvas_get_transform (canvas);
  CreasePoint from, to;

  if (self->painting || self->mode == CREASE_BRUSH_FILL || vt->image_width <= 0
      || crease_document_get_labels (self->doc) == NULL
      || (state & (GDK_CONTROL_MASK | GDK_ALT_MASK)))
    return FALSE;
  if (keyval == GDK_KEY_space)
    {
      if (!self->keyed)
        return FALSE;   /* Space held pans */
      paint_keyed (self, self->key_at, self->key_at);
      return TRUE;
    }
  start_keyed (self, canvas);
  from = to = self->key_at;
  switch (keyval)
    {
    case GDK_KEY_Left: to.x -= step; break;
    case GDK_KEY_Right: to.x += step; break;
    case GDK_KEY_Up: to.y -= step; break;
    case GDK_KEY_Down: to.y += step; break;
    default: return FALSE;
    }
  to.x = CLAMP (to.x, 0, vt->image_width - 1);
  to.y = CLAMP (to.y, 0, vt->image_height - 1);
  self->key_at = to;
  if (state & GDK_SHIFT_MASK)
    paint_keyed (self, from, to);
  gtk_widget_queue_draw (GTK_WIDGET (canvas));
  return TRUE;
}

static void
tool_leave (gpointer data, CreaseCanvas *canvas)
{
  gtk_widget_queue_draw (GTK_WIDGET (canvas));
}

static gboolean
tool_key (gpointer data, CreaseCanvas *canvas, guint keyval, GdkModifierType state)
{
  CreaseBrushTool *self = data;

  if (keyval == GDK_KEY_bracketleft)
    crease_brush_tool_set_radius (self, self->radius / 1.25);
  else if (keyval == GDK_KEY_bracketright)
    crease_brush_tool_set_radius (self, self->radius * 1.25);
  else
    return key_brush (self, canvas, keyval, state);
  if (self->radius_notify)
    self->radius_notify (self->radius, self->radius_data);
  return TRUE;
}

static const CreaseCanvasTool brush_vtable = {
  .press = tool_press,
  .drag = tool_drag,
  .release = tool_release,
  .motion = tool_motion,
  .leave = tool_leave,
  .key = tool_key,
};

static void
draw (CreaseCanvas *canvas, cairo_t *cr, gpointer data)
{
  CreaseBrushTool *self = data;
  double x, y;
  GdkRGBA c;

  if (!self->active || (!self->painting && self->mode == CREASE_BRUSH_FILL))
    return;
  if (self->keyed)
    crease_canvas_to_view (canvas, self->key_at.x, self->key_at.y, &x, &y);
  else if (!crease_canvas_get_pointer (canvas, &x, &y))
    return;
  crease_region_color (self->region, &c);
  cairo_set_line_width (cr, 1.5);
  if (self->mode == CREASE_BRUSH_ERASE)
    cairo_set_source_rgb (cr, 1, 1, 1);
  else
    gdk_cairo_set_source_rgba (cr, &c);
  cairo_arc (cr, x, y, MAX (self->radius * crease_canvas_get_transform (canvas)->scale, 1), 0,
             2 * G_PI);
  cairo_stroke (cr);
  if (self->keyed)
    {
      /* A cross at its centre: the keyboard's brush, not the pointer's. */
      cairo_move_to (cr, x - 5, y);
      cairo_line_to (cr, x + 5, y);
      cairo_move_to (cr, x, y - 5);
      cairo_line_to (cr, x, y + 5);
      cairo_stroke (cr);
    }
}

CreaseBrushTool *
crease_brush_tool_new (CreaseDocument *doc, CreaseCanvas *canvas)
{
  CreaseBrushTool *self = g_new0 (CreaseBrushTool, 1);

  self->doc = g_object_ref (doc);
  self->canvas = canvas;
  self->region = 1;
  self->radius = 12;
  self->visible = TRUE;
  self->opacity = 0.45;
  self->painted_id = g_signal_connect (doc, "labels-painted", G_CALLBACK (on_painted), self);
  self->changed_id = g_signal_connect (doc, "changed", G_CALLBACK (on_changed), self);
  crease_canvas_add_draw_func (canvas, draw, self);
  rebuild (self);
  return self;
}

void
crease_brush_tool_free (CreaseBrushTool *self)
{
  if (self == NULL)
    return;
  if (self->painting)
    crease_document_end_group (self->doc);
  g_clear_signal_handler (&self->painted_id, self->doc);
  g_clear_signal_handler (&self->changed_id, self->doc);
  g_clear_object (&self->doc);
  g_clear_pointer (&self->surface, cairo_surface_destroy);
  g_free (self);
}

void
crease_brush_tool_set_active (CreaseBrushTool *self, gboolean active)
{
  self->active = active;
  self->keyed = FALSE;
  if (active)
    crease_canvas_set_tool (self->canvas, &brush_vtable, self);
  gtk_widget_queue_draw (GTK_WIDGET (self->canvas));
}

void
crease_brush_tool_set_region (CreaseBrushTool *self, int region)
{
  self->region = CLAMP (region, 1, CREASE_DOCUMENT_MAX_REGIONS);
}

int
crease_brush_tool_get_region (CreaseBrushTool *self)
{
  return self->region;
}

void
crease_brush_tool_set_mode (CreaseBrushTool *self, CreaseBrushMode mode)
{
  self->mode = mode;
}

void
crease_brush_tool_set_radius (CreaseBrushTool *self, double radius)
{
  self->radius = CLAMP (radius, 1, 500);
  gtk_widget_queue_draw (GTK_WIDGET (self->canvas));
}

double
crease_brush_tool_get_radius (CreaseBrushTool *self)
{
  return self->radius;
}

void
crease_brush_tool_set_overlay (CreaseBrushTool *self, gboolean visible, double opacity)
{
  self->visible = visible;
  self->opacity = CLAMP (opacity, 0, 1);
  show (self);
}

void
crease_brush_tool_set_radius_notify (CreaseBrushTool *self, void (*func) (double, gpointer),
                                     gpointer data)
{
  self->radius_notify = func;
  self->radius_data = data;
}
