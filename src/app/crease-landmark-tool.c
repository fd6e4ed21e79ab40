/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Landmark editing on one input view: select, drag, box, group transform, nudge, mirror. */
#include "config.h"

#include <glib/gi18n.h>
#include <math.h>

#include "crease-landmark-tool.h"
#include "crease-palette.h"

/* At marker scale 1, in view pixels; the hit area never under MIN_HIT_RADIUS, so that a
 * landmark stays easy to grab at a low zoom. */
#define HIT_RADIUS 8.0
#define MIN_HIT_RADIUS 5.0
#define DOT_RADIUS 2.5
#define RING_RADIUS 7.0

typedef enum { MODE_NONE, MODE_MOVE, MODE_TRANSFORM, MODE_BOX, MODE_PLACE } Mode;

/* The zoom level's box at the bottom right ("400 %" and its margins) and a gap. */
#define ZOOM_CORNER 84

struct _CreaseLandmarkTool {
  CreaseDocument *doc;
  CreaseRole role;
  CreaseCanvas *canvas;
  gulong changed_id;

  gboolean selected[CREASE_N_FULL];
  int hover;
  gboolean mirror;
  GArray *folded;             /* of int */
  char *fold_reason;
  gboolean detecting;             /* a detection runs on this photo: no placement meanwhile */
  CreaseLandmarks *repaired;  /* where the last result's repairs put them, or NULL */

  Mode mode;
  CreaseLandmarks *start;     /* the landmarks when a move began */
  CreasePoint start_pointer;  /* image coordinates */
  double box_x0, box_y0, box_x1, box_y1;   /* view coordinates */
  gboolean box_add;

  int n_clicks;               /* three-click placement */
  CreasePoint clicks[3];
};

static const CreaseLandmarks *
landmarks (CreaseLandmarkTool *self)
{
  return crease_document_get_landmarks (self->doc, self->role);
}

static void
redraw (CreaseLandmarkTool *self)
{
  gtk_widget_queue_draw (GTK_WIDGET (self->canvas));
}

static double
marker_scale (CreaseLandmarkTool *self)
{
  return crease_landmark_marker_scale (crease_canvas_get_transform (self->canvas)->scale);
}

static int
hit_test (CreaseLandmarkTool *self, double x, double y)
{
  const CreaseLandmarks *lm = landmarks (self);
  double radius = MAX (MIN_HIT_RADIUS, HIT_RADIUS * marker_scale (self));
  double best = radius * radius;
  int hit = -1;

  if (lm == NULL)
    return -1;
  for (int i = 0; i < lm->n; i++)
    {
      double vx, vy, d2;

      crease_canvas_to_view (self->canvas, lm->points[i].x, lm->points[i].y, &vx, &vy);
      d2 = (vx - x) * (vx - x) + (vy - y) * (vy - y);
      if (d2 <= best)
        {
          best = d2;
          hit = i;
        }
    }
  return hit;
}

static int
n_selected (CreaseLandmarkTool *self)
{
  int n = 0;

  for (int i = 0; i < CREASE_N_FULL; i++)
    n += self->selected[i];
  return n;
}

static void
clear_selection (CreaseLandmarkTool *self)
{
  for (int i = 0; i < CREASE_N_FULL; i++)
    self->selected[i] = FALSE;
}

/* The unit vector along the eye line of @lm: a mirror edit flips motion along it. */
static CreasePoint
eye_axis (const CreaseLandmarks *lm)
{
  static const int right[6] = { 36, 37, 38, 39, 40, 41 }, left[6] = { 42, 43, 44, 45, 46, 47 };
  CreasePoint r = crease_landmarks_centroid (lm, right, 6);
  CreasePoint l = crease_landmarks_centroid (lm, left, 6);
  double dx = l.x - r.x, dy = l.y - r.y, len = hypot (dx, dy);

  if (!(len > 0))
    return (CreasePoint) { 1, 0 };
  return (CreasePoint) { dx / len, dy / len };
}

/* Applies per-point displacements of the selected points to a copy of @from, and their
 * mirror images to unselected partners when mirroring; the points moved are marked as
 * placed by hand (doc/algorithm.md §1: the repairs leave them). */
static CreaseLandmarks *
displaced (CreaseLandmarkTool *self, const CreaseLandmarks *from, const CreasePoint *delta)
{
  CreaseLandmarks *out = crease_landmarks_copy (from);
  CreasePoint u = eye_axis (from);

  for (int i = 0; i < from->n; i++)
    {
      int j;
      double along;

      if (!self->selected[i])
        continue;
      out->points[i].x = from->points[i].x + delta[i].x;
      out->points[i].y = from->points[i].y + delta[i].y;
      j = crease_landmark_mirror (i);
      if (!self->mirror || j == i || j < 0 || j >= from->n || self->selected[j])
        continue;
      along = delta[i].x * u.x + delta[i].y * u.y;
      out->points[j].x = from->points[j].x + delta[i].x - 2 * along * u.x;
      out->points[j].y = from->points[j].y + delta[i].y - 2 * along * u.y;
    }
  return out;
}

/* Marks the points of @moved that lie elsewhere than in @from as placed by hand. */
static void
mark_moved (CreaseLandmarks *moved, const CreaseLandmarks *from)
{
  for (int i = 0; i < moved->n; i++)
    if (moved->points[i].x != from->points[i].x || moved->points[i].y != from->points[i].y)
      crease_landmarks_set_hand (moved, i, TRUE);
}

/* Drops the hand marks of the selected points, one undo step: the repairs may move them
 * again. FALSE when none was marked. */
static gboolean
let_repair_selected (CreaseLandmarkTool *self, const CreaseLandmarks *lm)
{
  g_autoptr (CreaseLandmarks) freed = crease_landmarks_copy (lm);

  for (int i = 0; i < lm->n; i++)
    if (self->selected[i])
      crease_landmarks_set_hand (freed, i, FALSE);
  if (crease_landmarks_equal (freed, lm))
    return FALSE;
  crease_document_set_landmarks (self->doc, self->role, freed);
  return TRUE;
}

static void
clamp_to_image (CreaseLandmarkTool *self, CreaseLandmarks *lm)
{
  CreaseImage *image = crease_document_get_image (self->doc, self->role);

  if (image == NULL)
    return;
  for (int i = 0; i < lm->n; i++)
    {
      lm->points[i].x = CLAMP (lm->points[i].x, 0, image->width - 1);
      lm->points[i].y = CLAMP (lm->points[i].y, 0, image->height - 1);
    }
}

static void
move_selection_to (CreaseLandmarkTool *self, CreasePoint pointer, gboolean transform)
{
  CreasePoint delta[CREASE_N_FULL] = { { 0, 0 } };
  g_autoptr (CreaseLandmarks) moved = NULL;
  const CreaseLandmarks *s = self->start;

  if (!transform)
    for (int i = 0; i < s->n; i++)
      delta[i] = (CreasePoint) { pointer.x - self->start_pointer.x, pointer.y - self->start_pointer.y };
  else
    {
      /* Ctrl+drag: rotate and scale the group about its centroid, following the pointer. */
      double cx = 0, cy = 0, ax, ay, bx, by, scale, angle, c, sn;
      int n = 0;

      for (int i = 0; i < s->n; i++)
        if (self->selected[i])
          {
            cx += s->points[i].x;
            cy += s->points[i].y;
            n++;
          }
      cx /= MAX (n, 1);
      cy /= MAX (n, 1);
      ax = self->start_pointer.x - cx;
      ay = self->start_pointer.y - cy;
      bx = pointer.x - cx;
      by = pointer.y - cy;
      if (hypot (ax, ay) < 1e-6)
        return;
      scale = hypot (bx, by) / hypot (ax, ay);
      angle = atan2 (by, bx) - atan2 (ay, ax);
      c = scale * cos (angle);
      sn = scale * sin (angle);
      for (int i = 0; i < s->n; i++)
        {
          double px = s->points[i].x - cx, py = s->points[i].y - cy;

          delta[i] = (CreasePoint) { cx + c * px - sn * py - s->points[i].x,
                                     cy + sn * px + c * py - s->points[i].y };
        }
    }
  moved = displaced (self, s, delta);
  clamp_to_image (self, moved);
  mark_moved (moved, s);
  crease_document_set_landmarks (self->doc, self->role, moved);
}

static void
begin_moving (CreaseLandmarkTool *self, CreasePoint pointer, Mode mode)
{
  g_clear_pointer (&self->start, crease_landmarks_free);
  self->start = crease_landmarks_copy (landmarks (self));
  self->start_pointer = pointer;
  self->mode = mode;
  crease_document_begin_group (self->doc);
}

static void
finish (CreaseLandmarkTool *self)
{
  if (self->mode == MODE_MOVE || self->mode == MODE_TRANSFORM)
    crease_document_end_group (self->doc);
  g_clear_pointer (&self->start, crease_landmarks_free);
  self->mode = MODE_NONE;
}

static gboolean
needs_placement (CreaseLandmarkTool *self)
{
  return landmarks (self) == NULL && crease_document_get_image (self->doc, self->role) != NULL;
}

static void
place_click (CreaseLandmarkTool *self, CreasePoint p)
{
  g_autoptr (CreaseLandmarks) placed = NULL;

  self->clicks[self->n_clicks++] = p;
  if (self->n_clicks < 3)
    {
      redraw (self);
      return;
    }
  self->n_clicks = 0;
  placed = crease_landmarks_from_three_points (self->clicks[0], self->clicks[1], self->clicks[2]);
  clamp_to_image (self, placed);
  crease_document_set_landmarks (self->doc, self->role, placed);
}

static void
tool_press (gpointer data, CreaseCanvas *canvas, double x, double y, GdkModifierType state)
{
  CreaseLandmarkTool *self = data;
  CreasePoint p;
  int hit;

  crease_canvas_to_image (canvas, x, y, &p.x, &p.y);
  if (needs_placement (self) && self->detecting)
    return;
  if (needs_placement (self))
    {
      self->mode = MODE_PLACE;
      place_click (self, p);
      return;
    }
  if (landmarks (self) == NULL)
    return;

  hit = hit_test (self, x, y);
  if (hit < 0)
    {
      self->mode = MODE_BOX;
      self->box_x0 = self->box_x1 = x;
      self->box_y0 = self->box_y1 = y;
      self->box_add = (state & GDK_SHIFT_MASK) != 0;
      return;
    }
  if (state & GDK_SHIFT_MASK)
    self->selected[hit] = TRUE;
  else if (!self->selected[hit])
    {
      clear_selection (self);
      self->selected[hit] = TRUE;
    }
  begin_moving (self, p, (state & GDK_CONTROL_MASK) && n_selected (self) > 1
                         ? MODE_TRANSFORM : MODE_MOVE);
  redraw (self);
}

static void
tool_drag (gpointer data, CreaseCanvas *canvas, double x, double y, GdkModifierType state)
{
  CreaseLandmarkTool *self = data;
  CreasePoint p;

  crease_canvas_to_image (canvas, x, y, &p.x, &p.y);
  switch (self->mode)
    {
    case MODE_MOVE:
    case MODE_TRANSFORM:
      move_selection_to (self, p, self->mode == MODE_TRANSFORM);
      break;
    case MODE_BOX:
      self->box_x1 = x;
      self->box_y1 = y;
      redraw (self);
      break;
    case MODE_PLACE:
    case MODE_NONE:
    default:
      break;
    }
}

static void
select_box (CreaseLandmarkTool *self)
{
  const CreaseLandmarks *lm = landmarks (self);
  double x0 = MIN (self->box_x0, self->box_x1), x1 = MAX (self->box_x0, self->box_x1);
  double y0 = MIN (self->box_y0, self->box_y1), y1 = MAX (self->box_y0, self->box_y1);

  if (!self->box_add)
    clear_selection (self);
  for (int i = 0; lm && i < lm->n; i++)
    {
      double vx, vy;

      crease_canvas_to_view (self->canvas, lm->points[i].x, lm->points[i].y, &vx, &vy);
      if (vx >= x0 && vx <= x1 && vy >= y0 && vy <= y1)
        self->selected[i] = TRUE;
    }
}

static void
tool_release (gpointer data, CreaseCanvas *canvas, double x, double y, GdkModifierType state)
{
  CreaseLandmarkTool *self = data;

  if (self->mode == MODE_BOX)
    select_box (self);
  finish (self);
  redraw (self);
}

static void
tool_motion (gpointer data, CreaseCanvas *canvas, double x, double y)
{
  CreaseLandmarkTool *self = data;
  int hit = hit_test (self, x, y);

  if (hit != self->hover || needs_placement (self))
    {
      self->hover = hit;
      redraw (self);
    }
}

static void
tool_leave (gpointer data, CreaseCanvas *canvas)
{
  CreaseLandmarkTool *self = data;

  self->hover = -1;
  redraw (self);
}

/* Tab or N, Shift+Tab or P: the one landmark after (before) the first selected, by index,
 * round the set; the first (last) when none is selected. */
static void
step_selection (CreaseLandmarkTool *self, const CreaseLandmarks *lm, int direction)
{
  int first = -1, next;

  for (int i = 0; i < lm->n && first < 0; i++)
    if (self->selected[i])
      first = i;
  if (first < 0)
    next = direction > 0 ? 0 : lm->n - 1;
  else
    next = (first + direction + lm->n) % lm->n;
  clear_selection (self);
  self->selected[next] = TRUE;
  redraw (self);
}

static gboolean
tool_key (gpointer data, CreaseCanvas *canvas, guint keyval, GdkModifierType state)
{
  CreaseLandmarkTool *self = data;
  double step = (state & GDK_SHIFT_MASK) ? 10 : 1, dx = 0, dy = 0;
  CreasePoint delta[CREASE_N_FULL];
  g_autoptr (CreaseLandmarks) moved = NULL;
  const CreaseLandmarks *lm = landmarks (self);

  switch (keyval)
    {
    case GDK_KEY_Left: dx = -step; break;
    case GDK_KEY_Right: dx = step; break;
    case GDK_KEY_Up: dy = -step; break;
    case GDK_KEY_Down: dy = step; break;
    case GDK_KEY_Escape:
      clear_selection (self);
      self->n_clicks = 0;
      redraw (self);
      return TRUE;
    case GDK_KEY_Tab:
    case GDK_KEY_ISO_Left_Tab:
    case GDK_KEY_n:
    case GDK_KEY_p:
      if (lm == NULL || (state & (GDK_CONTROL_MASK | GDK_ALT_MASK)))
        return FALSE;
      step_selection (self, lm, keyval == GDK_KEY_p || keyval == GDK_KEY_ISO_Left_Tab
                                || (state & GDK_SHIFT_MASK) ? -1 : 1);
      return TRUE;
    case GDK_KEY_r:
      if (lm == NULL || (state & (GDK_CONTROL_MASK | GDK_ALT_MASK)) || self->mode != MODE_NONE)
        return FALSE;
      return let_repair_selected (self, lm);
    case GDK_KEY_a:
      if (!(state & GDK_CONTROL_MASK) || lm == NULL)
        return FALSE;
      for (int i = 0; i < lm->n; i++)
        self->selected[i] = TRUE;
      redraw (self);
      return TRUE;
    default:
      return FALSE;
    }
  if (lm == NULL || n_selected (self) == 0 || self->mode != MODE_NONE)
    return FALSE;
  for (int i = 0; i < CREASE_N_FULL; i++)
    delta[i] = (CreasePoint) { dx, dy };
  moved = displaced (self, lm, delta);
  clamp_to_image (self, moved);
  mark_moved (moved, lm);
  crease_document_set_landmarks (self->doc, self->role, moved);
  return TRUE;
}

static const CreaseCanvasTool landmark_vtable = {
  .press = tool_press,
  .drag = tool_drag,
  .release = tool_release,
  .motion = tool_motion,
  .leave = tool_leave,
  .key = tool_key,
};

/* --- Drawing --- */

static gboolean
is_folded (CreaseLandmarkTool *self, int index)
{
  for (guint i = 0; self->folded && i < self->folded->len; i++)
    if (g_array_index (self->folded, int, i) == index)
      return TRUE;
  return FALSE;
}

static void
draw_outline (CreaseLandmarkTool *self, cairo_t *cr, const CreaseLandmarks *lm, int from,
              int to, gboolean closed)
{
  for (int i = from; i <= to && i < lm->n; i++)
    {
      double x, y;

      crease_canvas_to_view (self->canvas, lm->points[i].x, lm->points[i].y, &x, &y);
      if (i == from)
        cairo_move_to (cr, x, y);
      else
        cairo_line_to (cr, x, y);
    }
  if (closed)
    cairo_close_path (cr);
  cairo_stroke (cr);
}

static void
draw_outlines (CreaseLandmarkTool *self, cairo_t *cr, const CreaseLandmarks *lm)
{
  static const struct { int from, to; gboolean closed; CreasePart part; } lines[] = {
    { 0, 16, FALSE, CREASE_PART_PROFILE }, { 17, 21, FALSE, CREASE_PART_RIGHT_BROW },
    { 22, 26, FALSE, CREASE_PART_LEFT_BROW }, { 27, 30, FALSE, CREASE_PART_NOSE },
    { 31, 35, FALSE, CREASE_PART_NOSE }, { 36, 41, TRUE, CREASE_PART_RIGHT_EYE },
    { 42, 47, TRUE, CREASE_PART_LEFT_EYE }, { 48, 59, TRUE, CREASE_PART_MOUTH },
    { 60, 67, TRUE, CREASE_PART_LIP }, { 68, 78, FALSE, CREASE_PART_PROFILE },
  };

  cairo_set_line_width (cr, 1);
  for (guint k = 0; k < G_N_ELEMENTS (lines); k++)
    {
      GdkRGBA c;

      crease_part_color (lines[k].part, &c);
      cairo_set_source_rgba (cr, c.red, c.green, c.blue, 0.55);
      draw_outline (self, cr, lm, lines[k].from, lines[k].to, lines[k].closed);
    }
}

static void
draw_text (CreaseLandmarkTool *self, cairo_t *cr, double x, double y, const char *text,
           const GdkRGBA *color)
{
  PangoLayout *layout = gtk_widget_create_pango_layout (GTK_WIDGET (self->canvas), text);
  int w, h;

  pango_layout_get_pixel_size (layout, &w, &h);
  cairo_set_source_rgba (cr, 0, 0, 0, 0.65);
  cairo_rectangle (cr, x - 3, y - 2, w + 6, h + 4);
  cairo_fill (cr);
  gdk_cairo_set_source_rgba (cr, color);
  cairo_move_to (cr, x, y);
  pango_cairo_show_layout (cr, layout);
  g_object_unref (layout);
}

/* The fold's hint, bottom left: wrapped to the view's width less the zoom level's corner,
 * so that it is neither cut off nor under it. */
static void
draw_fold_hint (CreaseLandmarkTool *self, cairo_t *cr, const GdkRGBA *color)
{
  double width = gtk_widget_get_width (GTK_WIDGET (self->canvas));
  double height = gtk_widget_get_height (GTK_WIDGET (self->canvas));
  PangoLayout *layout = gtk_widget_create_pango_layout (GTK_WIDGET (self->canvas), self->fold_reason);
  int w, h;

  pango_layout_set_width (layout, (int) MAX (40, width - 16 - ZOOM_CORNER) * PANGO_SCALE);
  pango_layout_set_wrap (layout, PANGO_WRAP_WORD_CHAR);
  pango_layout_get_pixel_size (layout, &w, &h);
  cairo_set_source_rgba (cr, 0, 0, 0, 0.65);
  cairo_rectangle (cr, 4, height - h - 10, w + 6, h + 4);
  cairo_fill (cr);
  crease_canvas_mark (self->canvas, "fold", 4, height - h - 10, w + 6, h + 4);
  gdk_cairo_set_source_rgba (cr, color);
  cairo_move_to (cr, 7, height - h - 8);
  pango_cairo_show_layout (cr, layout);
  g_object_unref (layout);
}

/* A landmark's dot: a square for one placed by hand, which the repairs leave. */
static void
dot (cairo_t *cr, double x, double y, double r, gboolean hand)
{
  if (hand)
    cairo_rectangle (cr, x - r, y - r, 2 * r, 2 * r);
  else
    cairo_arc (cr, x, y, r, 0, 2 * G_PI);
  cairo_fill (cr);
}

static void
draw_points (CreaseLandmarkTool *self, cairo_t *cr, const CreaseLandmarks *lm)
{
  double k = marker_scale (self);

  for (int i = 0; i < lm->n; i++)
    {
      double x, y, r = DOT_RADIUS * k;
      GdkRGBA c;

      crease_canvas_to_view (self->canvas, lm->points[i].x, lm->points[i].y, &x, &y);
      crease_part_color (crease_part_of (i), &c);
      if (is_folded (self, i))
        {
          c = (GdkRGBA) { 1, 0.1, 0.1, 1 };
          r = 2 * DOT_RADIUS * k;
        }
      if (self->selected[i] || i == self->hover)
        {
          cairo_set_source_rgb (cr, 1, 1, 1);
          cairo_arc (cr, x, y, r + 2.5 * k, 0, 2 * G_PI);
          cairo_fill (cr);
        }
      cairo_set_source_rgb (cr, 0, 0, 0);
      dot (cr, x, y, r + 1, crease_landmarks_is_hand (lm, i));
      gdk_cairo_set_source_rgba (cr, &c);
      dot (cr, x, y, r, crease_landmarks_is_hand (lm, i));
    }
}

/* doc/algorithm.md §1, §3: each repaired landmark gets an amber ring, and a line to
 * where the repair put it (a dot), so that the user sees what Apply Repairs would do. */
static void
draw_repairs (CreaseLandmarkTool *self, cairo_t *cr, const CreaseLandmarks *lm)
{
  double k = marker_scale (self);

  if (self->repaired == NULL || self->repaired->n != lm->n)
    return;
  cairo_set_line_width (cr, MAX (1.0, 1.5 * k));
  for (int i = 0; i < lm->n; i++)
    {
      const CreasePoint *p = &lm->points[i], *q = &self->repaired->points[i];
      double x, y, qx, qy;

      if (p->x == q->x && p->y == q->y)
        continue;
      crease_canvas_to_view (self->canvas, p->x, p->y, &x, &y);
      crease_canvas_to_view (self->canvas, q->x, q->y, &qx, &qy);
      cairo_set_source_rgb (cr, 1, 0.7, 0.1);
      cairo_new_sub_path (cr);
      cairo_arc (cr, x, y, RING_RADIUS * k, 0, 2 * G_PI);
      cairo_stroke (cr);
      cairo_move_to (cr, x, y);
      cairo_line_to (cr, qx, qy);
      cairo_stroke (cr);
      cairo_arc (cr, qx, qy, MAX (1.0, 2 * k), 0, 2 * G_PI);
      cairo_fill (cr);
    }
}

const char *
crease_landmark_tool_get_prompt (CreaseLandmarkTool *self)
{
  static const char *prompts[3] = {
    N_("Click the centre of the right eye (the subject's right)"),
    N_("Click the centre of the left eye"),
    N_("Click the centre of the mouth"),
  };

  if (!needs_placement (self))
    return NULL;
  /* What to click is said once the detection has not placed them. */
  if (self->detecting)
    return _("Detecting landmarks…");
  return _(prompts[self->n_clicks]);
}

static void
draw_placement (CreaseLandmarkTool *self, cairo_t *cr)
{
  GdkRGBA white = { 1, 1, 1, 1 };

  draw_text (self, cr, 10, 30, crease_landmark_tool_get_prompt (self), &white);
  for (int i = 0; i < self->n_clicks; i++)
    {
      double x, y;

      crease_canvas_to_view (self->canvas, self->clicks[i].x, self->clicks[i].y, &x, &y);
      cairo_set_source_rgb (cr, 1, 1, 0);
      cairo_arc (cr, x, y, 4, 0, 2 * G_PI);
      cairo_fill (cr);
    }
}

static void
draw (CreaseCanvas *canvas, cairo_t *cr, gpointer data)
{
  CreaseLandmarkTool *self = data;
  const CreaseLandmarks *lm = landmarks (self);
  GdkRGBA white = { 1, 1, 1, 1 }, red = { 1, 0.35, 0.35, 1 };

  if (needs_placement (self))
    {
      draw_placement (self, cr);
      return;
    }
  if (lm == NULL)
    return;
  draw_outlines (self, cr, lm);
  draw_points (self, cr, lm);
  draw_repairs (self, cr, lm);
  if (self->hover >= 0 && self->hover < lm->n)
    {
      g_autofree char *text = g_strdup_printf ("%d · %s", self->hover,
                                               _(crease_part_name (crease_part_of (self->hover))));
      double x, y;

      crease_canvas_to_view (canvas, lm->points[self->hover].x, lm->points[self->hover].y, &x, &y);
      draw_text (self, cr, x + 10, y - 22, text, &white);
    }
  if (self->mode == MODE_BOX)
    {
      cairo_set_source_rgba (cr, 1, 1, 1, 0.8);
      cairo_set_line_width (cr, 1);
      cairo_rectangle (cr, MIN (self->box_x0, self->box_x1) + 0.5, MIN (self->box_y0, self->box_y1) + 0.5,
                       fabs (self->box_x1 - self->box_x0), fabs (self->box_y1 - self->box_y0));
      cairo_stroke (cr);
    }
  if (self->fold_reason != NULL)
    draw_fold_hint (self, cr, &red);
}

/* --- Public --- */

double
crease_landmark_marker_scale (double zoom)
{
  return CLAMP (zoom / 0.6, 0.45, 1.0);
}

void
crease_landmark_tool_set_detecting (CreaseLandmarkTool *self, gboolean detecting)
{
  self->detecting = detecting;
  if (detecting)
    self->n_clicks = 0;
  redraw (self);
}

static void
on_changed (CreaseDocument *doc, guint what, CreaseLandmarkTool *self)
{
  if (what & (CREASE_CHANGE_LANDMARKS | CREASE_CHANGE_PHOTO))
    {
      if (landmarks (self) == NULL)
        clear_selection (self);
      redraw (self);
    }
}

CreaseLandmarkTool *
crease_landmark_tool_new (CreaseDocument *doc, CreaseRole role, CreaseCanvas *canvas)
{
  CreaseLandmarkTool *self = g_new0 (CreaseLandmarkTool, 1);

  self->doc = g_object_ref (doc);
  self->role = role;
  self->canvas = canvas;
  self->hover = -1;
  self->changed_id = g_signal_connect (doc, "changed", G_CALLBACK (on_changed), self);
  crease_canvas_add_draw_func (canvas, draw, self);
  return self;
}

void
crease_landmark_tool_free (CreaseLandmarkTool *self)
{
  if (self == NULL)
    return;
  if (self->mode == MODE_MOVE || self->mode == MODE_TRANSFORM)
    crease_document_end_group (self->doc);
  g_clear_signal_handler (&self->changed_id, self->doc);
  g_clear_object (&self->doc);
  g_clear_pointer (&self->start, crease_landmarks_free);
  g_clear_pointer (&self->folded, g_array_unref);
  g_clear_pointer (&self->repaired, crease_landmarks_free);
  g_free (self->fold_reason);
  g_free (self);
}

void
crease_landmark_tool_activate (CreaseLandmarkTool *self)
{
  crease_canvas_set_tool (self->canvas, &landmark_vtable, self);
}

void
crease_landmark_tool_set_mirror (CreaseLandmarkTool *self, gboolean mirror)
{
  self->mirror = mirror;
}

void
crease_landmark_tool_set_folded (CreaseLandmarkTool *self, const GArray *indices,
                                 const char *reason)
{
  g_clear_pointer (&self->folded, g_array_unref);
  g_clear_pointer (&self->fold_reason, g_free);
  if (indices != NULL)
    {
      self->folded = g_array_sized_new (FALSE, FALSE, sizeof (int), indices->len);
      g_array_append_vals (self->folded, indices->data, indices->len);
      self->fold_reason = g_strdup (reason);
    }
  redraw (self);
}

void
crease_landmark_tool_set_repaired (CreaseLandmarkTool *self, const CreaseLandmarks *repaired)
{
  g_clear_pointer (&self->repaired, crease_landmarks_free);
  if (repaired != NULL)
    self->repaired = crease_landmarks_copy (repaired);
  redraw (self);
}

gboolean
crease_landmark_tool_has_repairs (CreaseLandmarkTool *self)
{
  const CreaseLandmarks *lm = landmarks (self);

  return self->repaired != NULL && lm != NULL && !crease_landmarks_equal (lm, self->repaired);
}

void
crease_landmark_tool_begin_move (CreaseLandmarkTool *self, int index)
{
  const CreaseLandmarks *lm = landmarks (self);

  g_return_if_fail (lm != NULL && index >= 0 && index < lm->n);
  finish (self);
  clear_selection (self);
  self->selected[index] = TRUE;
  begin_moving (self, lm->points[index], MODE_MOVE);
}

void
crease_landmark_tool_move_to (CreaseLandmarkTool *self, CreasePoint to)
{
  g_return_if_fail (self->mode == MODE_MOVE);
  move_selection_to (self, to, FALSE);
}

void
crease_landmark_tool_end_move (CreaseLandmarkTool *self)
{
  finish (self);
  redraw (self);
}
