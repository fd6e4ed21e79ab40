/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The result view's content: which result texture, split, flip and heat maps are shown. */
#include "config.h"

#include <glib/gi18n.h>

#include "crease-palette.h"
#include "crease-result-view.h"

struct _CreaseResultView {
  CreaseCanvas *canvas;
  CreaseResultMode mode;
  gboolean flipped;
  CreaseMethods pair[2];    /* the two methods compared: first, second */
  char *description;
  gboolean overlay_visible;
  double overlay_opacity;
  gboolean has_result;
  CreaseTextures fresh;     /* the textures that are of the result shown */
  CreaseResultMode drawn_mode;   /* of the picture on screen */
  char *stale;              /* why the picture no longer matches the document, or NULL */
  double heat_scale;        /* of the heat maps shown */
  GdkTexture *mapped[CREASE_N_MAPPINGS], *d_syn[CREASE_N_MAPPINGS];   /* crease_mappings */
  GdkTexture *warp, *d_src, *labels;
  GdkTexture *frame;        /* the timeline's frame shown instead, or NULL */
  gboolean mouth_visible;
  CreaseMouthOutline *mouth;   /* the filled mouth, made on the worker; NULL: none */
};

static const char *mode_names[] = { "first", "second", "warp", "split", "difference" };

CreaseResultMode
crease_result_mode_from_string (const char *name)
{
  for (guint i = 0; i < G_N_ELEMENTS (mode_names); i++)
    if (g_strcmp0 (name, mode_names[i]) == 0)
      return i;
  return CREASE_RESULT_FIRST;
}

const char *
crease_result_mode_to_string (CreaseResultMode mode)
{
  return mode < G_N_ELEMENTS (mode_names) ? mode_names[mode] : mode_names[0];
}

/* The method shown first: the pair's first, or its second when flipped. */
static CreaseMethods
method_at (CreaseResultView *self, int side)
{
  return self->pair[self->flipped ? 1 - side : side];
}

static GdkTexture *
mapped_of (CreaseResultView *self, CreaseMethods method)
{
  int k = crease_mapping_index (method);

  return k < 0 ? NULL : self->mapped[k];
}

static GdkTexture *
d_syn_of (CreaseResultView *self, CreaseMethods method)
{
  int k = crease_mapping_index (method);

  return k < 0 ? NULL : self->d_syn[k];
}

static void describe (CreaseResultView *self);

/* The pictures of the mode, or nothing while one of them is not of the result shown (a
 * view made on the worker when shown): the last pictures and their caption stay until it
 * comes, never an older result's picture. */
static void
show (CreaseResultView *self)
{
  GdkTexture *a = NULL, *b = NULL;
  CreaseTextures shown = crease_result_view_needs_now (self) & ~CREASE_TEXTURE_LABELS;

  if (self->frame == NULL && self->has_result && (shown & ~self->fresh) != 0)
    return;

  switch (self->mode)
    {
    case CREASE_RESULT_FIRST:
      a = mapped_of (self, method_at (self, 0));
      break;
    case CREASE_RESULT_SECOND:
      a = mapped_of (self, method_at (self, 1));
      break;
    case CREASE_RESULT_WARP:
      a = self->warp;
      break;
    case CREASE_RESULT_SPLIT:
      a = mapped_of (self, method_at (self, 0));
      b = mapped_of (self, method_at (self, 1));
      break;
    case CREASE_RESULT_DIFFERENCE:
      a = self->d_src;
      b = d_syn_of (self, method_at (self, 0));
      break;
    default:
      break;
    }
  if (a == NULL)
    a = self->warp;
  if (self->frame != NULL)
    {
      a = self->frame;
      b = NULL;
    }
  self->drawn_mode = self->mode;
  describe (self);
  crease_canvas_set_texture (self->canvas, a);
  crease_canvas_set_split (self->canvas, a ? b : NULL);
  crease_canvas_set_overlay (self->canvas,
                             self->overlay_visible && self->mode != CREASE_RESULT_DIFFERENCE
                             && self->frame == NULL ? self->labels : NULL,
                             self->overlay_opacity);
}

void
crease_result_view_set_frame (CreaseResultView *self, GdkTexture *frame)
{
  if (frame == self->frame)
    return;
  g_set_object (&self->frame, frame);
  show (self);
}

gboolean
crease_result_view_frame_shown (CreaseResultView *self)
{
  return self->frame != NULL;
}

gboolean
crease_result_view_mouth_shown (CreaseResultView *self)
{
  return self->mouth_visible && self->mouth != NULL && self->stale == NULL
         && self->has_result && self->frame == NULL && self->mode != CREASE_RESULT_DIFFERENCE;
}

/* Takes @outline (transfer full, nullable: no mouth filled). */
void
crease_result_view_take_mouth (CreaseResultView *self, CreaseMouthOutline *outline)
{
  g_clear_pointer (&self->mouth, crease_mouth_outline_free);
  self->mouth = outline;
  gtk_widget_queue_draw (GTK_WIDGET (self->canvas));
}

void
crease_result_view_set_mouth_visible (CreaseResultView *self, gboolean visible)
{
  self->mouth_visible = visible;
  gtk_widget_queue_draw (GTK_WIDGET (self->canvas));
}

/* The filled mouth over the picture: a light tint and a 2 px outline, at any zoom. */
static void
draw_mouth (CreaseResultView *self, CreaseCanvas *canvas, cairo_t *cr)
{
  const CreaseViewTransform *vt = crease_canvas_get_transform (canvas);
  const CreaseMouthOutline *m = self->mouth;
  const float *e = (const float *) (void *) m->edges->data;
  cairo_pattern_t *pattern;
  GdkRGBA c;

  crease_mouth_color (&c);
  cairo_save (cr);
  cairo_translate (cr, vt->offset_x, vt->offset_y);
  cairo_scale (cr, vt->scale, vt->scale);
  cairo_translate (cr, m->x - 0.5, m->y - 0.5);
  cairo_scale (cr, m->scale, m->scale);
  pattern = cairo_pattern_create_for_surface (m->tint);
  cairo_pattern_set_filter (pattern, CAIRO_FILTER_NEAREST);
  cairo_set_source_rgba (cr, c.red, c.green, c.blue, 0.25);
  cairo_mask (cr, pattern);
  cairo_pattern_destroy (pattern);
  cairo_restore (cr);
  /* Paths are kept in device space: built under the view transform, stroked without it. */
  cairo_save (cr);
  cairo_translate (cr, vt->offset_x, vt->offset_y);
  cairo_scale (cr, vt->scale, vt->scale);
  cairo_new_path (cr);
  for (guint i = 0; i + 3 < m->edges->len; i += 4)
    {
      cairo_move_to (cr, e[i], e[i + 1]);
      cairo_line_to (cr, e[i + 2], e[i + 3]);
    }
  cairo_restore (cr);
  cairo_set_source_rgba (cr, c.red, c.green, c.blue, 1);
  cairo_set_line_width (cr, 2);
  cairo_set_line_cap (cr, CAIRO_LINE_CAP_SQUARE);
  cairo_stroke (cr);
}

/* An out-of-date picture is dimmed under a label saying why, until the next result. */
static void
draw_stale (CreaseResultView *self, CreaseCanvas *canvas, cairo_t *cr)
{
  int width = gtk_widget_get_width (GTK_WIDGET (canvas));
  int height = gtk_widget_get_height (GTK_WIDGET (canvas));
  g_autofree char *text = g_strdup_printf (_("Out of date: %s"), self->stale);
  PangoLayout *layout = gtk_widget_create_pango_layout (GTK_WIDGET (canvas), text);
  int w, h;

  cairo_set_source_rgba (cr, 0.1, 0.1, 0.1, 0.6);
  cairo_paint (cr);
  pango_layout_set_width (layout, MAX (1, width - 32) * PANGO_SCALE);
  pango_layout_set_wrap (layout, PANGO_WRAP_WORD_CHAR);
  pango_layout_set_alignment (layout, PANGO_ALIGN_CENTER);
  pango_layout_get_pixel_size (layout, &w, &h);
  cairo_set_source_rgba (cr, 0, 0, 0, 0.7);
  cairo_rectangle (cr, 8, (height - h) / 2.0 - 8, width - 16, h + 16);
  cairo_fill (cr);
  cairo_set_source_rgb (cr, 1, 0.85, 0.4);
  cairo_move_to (cr, 16, (height - h) / 2.0);
  pango_cairo_show_layout (cr, layout);
  g_object_unref (layout);
}

/* The strip at the result view's right edge that the colour bar takes in Diff mode. */
#define COLOUR_BAR_STRIP 96

/* The heat maps' colour bar, at the right edge: +scale red at the top, 0 white, -scale
 * blue, in grey levels of Y (doc/algorithm.md §7: D_src = se - sn, D_syn = Y_te - tn). */
static void
draw_colour_bar (CreaseResultView *self, CreaseCanvas *canvas, cairo_t *cr)
{
  int width = gtk_widget_get_width (GTK_WIDGET (canvas));
  int height = gtk_widget_get_height (GTK_WIDGET (canvas));
  int left = width - (int) crease_canvas_get_reserve_right (canvas) + 4;
  int bar_h = MAX (40, height / 2), bar_w = 14, x = left + 6, y = (height - bar_h) / 2;
  cairo_pattern_t *ramp = cairo_pattern_create_linear (0, y, 0, y + bar_h);
  g_autofree char *top = g_strdup_printf ("+%.0f", self->heat_scale);
  g_autofree char *bottom = g_strdup_printf ("−%.0f", self->heat_scale);
  const char *labels[3] = { top, "0", bottom };
  PangoLayout *unit = gtk_widget_create_pango_layout (GTK_WIDGET (canvas), _("grey levels"));
  int uw, uh;

  pango_layout_get_pixel_size (unit, &uw, &uh);
  cairo_save (cr);
  cairo_set_source_rgba (cr, 0, 0, 0, 0.55);
  cairo_rectangle (cr, left, y - uh - 8, width - 4 - left, bar_h + uh + 24);
  crease_canvas_mark (canvas, "colour-bar", left, y - uh - 8, width - 4 - left, bar_h + uh + 24);
  cairo_fill (cr);
  /* The palette's diverging map: red -> white -> blue, linear in the value. */
  cairo_pattern_add_color_stop_rgb (ramp, 0, 1, 0, 0);
  cairo_pattern_add_color_stop_rgb (ramp, 0.5, 1, 1, 1);
  cairo_pattern_add_color_stop_rgb (ramp, 1, 0, 0, 1);
  cairo_set_source (cr, ramp);
  cairo_rectangle (cr, x, y, bar_w, bar_h);
  cairo_fill (cr);
  cairo_pattern_destroy (ramp);
  cairo_set_source_rgb (cr, 1, 1, 1);
  for (int k = 0; k < 3; k++)
    {
      PangoLayout *layout = gtk_widget_create_pango_layout (GTK_WIDGET (canvas), labels[k]);
      int lw, lh;

      pango_layout_get_pixel_size (layout, &lw, &lh);
      cairo_move_to (cr, x + bar_w + 4, y + k * bar_h / 2.0 - lh / 2.0);
      pango_cairo_show_layout (cr, layout);
      g_object_unref (layout);
    }
  cairo_move_to (cr, left + 4, y - uh - 6);
  pango_cairo_show_layout (cr, unit);
  g_object_unref (unit);
  cairo_restore (cr);
}

/* Says what is shown, bottom left, so that a screenshot tells DaWF from ERI. */
static void
draw_caption (CreaseCanvas *canvas, cairo_t *cr, gpointer data)
{
  CreaseResultView *self = data;
  PangoLayout *layout;
  int w, h;

  if (!self->has_result)
    return;
  if (crease_result_view_mouth_shown (self))
    draw_mouth (self, canvas, cr);
  if (self->drawn_mode == CREASE_RESULT_DIFFERENCE && self->d_src != NULL && self->heat_scale > 0)
    draw_colour_bar (self, canvas, cr);
  if (self->stale != NULL)
    draw_stale (self, canvas, cr);
  layout = gtk_widget_create_pango_layout (GTK_WIDGET (canvas), crease_result_view_describe (self));
  pango_layout_get_pixel_size (layout, &w, &h);
  cairo_set_source_rgba (cr, 0, 0, 0, 0.55);
  cairo_rectangle (cr, 0, gtk_widget_get_height (GTK_WIDGET (canvas)) - h - 4, w + 12, h + 4);
  cairo_fill (cr);
  cairo_set_source_rgb (cr, 1, 1, 1);
  cairo_move_to (cr, 6, gtk_widget_get_height (GTK_WIDGET (canvas)) - h - 2);
  pango_cairo_show_layout (cr, layout);
  g_object_unref (layout);
}

CreaseResultView *
crease_result_view_new (CreaseCanvas *canvas)
{
  CreaseResultView *self = g_new0 (CreaseResultView, 1);

  self->canvas = canvas;
  crease_canvas_add_draw_func (canvas, draw_caption, self);
  self->overlay_visible = FALSE;
  self->overlay_opacity = 0.35;
  self->pair[0] = CREASE_METHOD_DAWF;
  self->pair[1] = CREASE_METHOD_ERI;
  return self;
}

static void
clear_textures (CreaseResultView *self)
{
  for (int k = 0; k < CREASE_N_MAPPINGS; k++)
    {
      g_clear_object (&self->mapped[k]);
      g_clear_object (&self->d_syn[k]);
    }
  g_clear_object (&self->warp);
  g_clear_object (&self->d_src);
  g_clear_object (&self->labels);
}

void
crease_result_view_clear (CreaseResultView *self)
{
  clear_textures (self);
  g_clear_pointer (&self->mouth, crease_mouth_outline_free);
  self->fresh = 0;
  self->has_result = FALSE;
  show (self);
}

void
crease_result_view_free (CreaseResultView *self)
{
  if (self == NULL)
    return;
  clear_textures (self);
  g_clear_object (&self->frame);
  g_clear_pointer (&self->mouth, crease_mouth_outline_free);
  g_free (self->stale);
  g_free (self->description);
  g_free (self);
}

void
crease_result_view_set_stale (CreaseResultView *self, const char *reason)
{
  if (g_strcmp0 (self->stale, reason) == 0)
    return;
  g_free (self->stale);
  self->stale = g_strdup (reason);
  gtk_widget_queue_draw (GTK_WIDGET (self->canvas));
}

const char *
crease_result_view_get_stale (CreaseResultView *self)
{
  return self->stale;
}

static void
take_one (GdkTexture **slot, GdkTexture **from)
{
  if (*from == NULL)
    return;
  g_clear_object (slot);
  *slot = g_steal_pointer (from);
}

void
crease_result_view_take (CreaseResultView *self, CreaseWorkerReply *reply)
{
  /* A new result: the textures it lacks are an older result's until made for it. */
  self->fresh = reply->textures_only ? self->fresh | reply->textures : reply->textures;
  self->has_result = TRUE;
  for (int k = 0; k < CREASE_N_MAPPINGS; k++)
    {
      take_one (&self->mapped[k], &reply->mapped[k]);
      take_one (&self->d_syn[k], &reply->d_syn[k]);
    }
  take_one (&self->warp, &reply->warp);
  if (reply->d_src != NULL)
    self->heat_scale = reply->heat_scale;
  take_one (&self->d_src, &reply->d_src);
  take_one (&self->labels, &reply->labels);
  show (self);
}

void
crease_result_view_set_mode (CreaseResultView *self, CreaseResultMode mode)
{
  self->mode = mode;
  /* Diff's colour bar has a strip of its own, off the picture. */
  crease_canvas_set_reserve_right (self->canvas, mode == CREASE_RESULT_DIFFERENCE ? COLOUR_BAR_STRIP : 0);
  show (self);
}

CreaseResultMode
crease_result_view_get_mode (CreaseResultView *self)
{
  return self->mode;
}

void
crease_result_view_flip (CreaseResultView *self)
{
  self->flipped = !self->flipped;
  show (self);
}

gboolean
crease_result_view_flipped (CreaseResultView *self)
{
  return self->flipped;
}

void
crease_result_view_set_pair (CreaseResultView *self, CreaseMethods first, CreaseMethods second)
{
  g_return_if_fail (crease_mapping_index (first) >= 0 && crease_mapping_index (second) >= 0);
  self->pair[0] = first;
  self->pair[1] = second;
  show (self);
  gtk_widget_queue_draw (GTK_WIDGET (self->canvas));
}

CreaseMethods
crease_result_view_shown_method (CreaseResultView *self)
{
  switch (self->mode)
    {
    case CREASE_RESULT_WARP:
      return CREASE_METHOD_WARP;
    case CREASE_RESULT_SECOND:
      return method_at (self, 1);
    default:
      return method_at (self, 0);
    }
}

void
crease_result_view_set_overlay (CreaseResultView *self, gboolean visible, double opacity)
{
  self->overlay_visible = visible;
  self->overlay_opacity = opacity;
  show (self);
}

CreaseMethods
crease_result_view_shown_methods (CreaseResultView *self)
{
  switch (self->mode)
    {
    case CREASE_RESULT_FIRST:
    case CREASE_RESULT_SECOND:
    case CREASE_RESULT_DIFFERENCE:
      return CREASE_METHOD_WARP | crease_result_view_shown_method (self);
    case CREASE_RESULT_WARP:
      return CREASE_METHOD_WARP;
    case CREASE_RESULT_SPLIT:
    default:
      return CREASE_METHOD_WARP | self->pair[0] | self->pair[1];
    }
}

CreaseTextures
crease_result_view_needs_now (CreaseResultView *self)
{
  CreaseTextures t = 0;

  if (self->mode == CREASE_RESULT_DIFFERENCE)
    t = CREASE_TEXTURE_HEAT | crease_texture_d_syn (crease_result_view_shown_method (self));
  else if (self->mode == CREASE_RESULT_WARP)
    t = CREASE_TEXTURE_WARP;
  else if (self->mode == CREASE_RESULT_SPLIT)
    t = crease_texture_rgb (self->pair[0]) | crease_texture_rgb (self->pair[1]);
  else
    t = crease_texture_rgb (crease_result_view_shown_method (self));
  if (self->overlay_visible)
    t |= CREASE_TEXTURE_LABELS;
  return t;
}

CreaseTextures
crease_result_view_needs_flipped (CreaseResultView *self)
{
  CreaseTextures t;

  self->flipped = !self->flipped;
  t = crease_result_view_needs_now (self);
  self->flipped = !self->flipped;
  return t;
}

gboolean
crease_result_view_complete (CreaseResultView *self)
{
  CreaseTextures need = crease_result_view_needs_now (self);

  return (self->fresh & need) == need;
}

const char *
crease_result_view_describe (CreaseResultView *self)
{
  return self->description ? self->description : "";
}

/* What the pictures about to be drawn show. */
static void
describe (CreaseResultView *self)
{
  const char *a = crease_method_label (method_at (self, 0));
  const char *b = crease_method_label (method_at (self, 1));

  g_free (self->description);
  switch (self->mode)
    {
    case CREASE_RESULT_FIRST:
      self->description = self->flipped ? g_strdup_printf (_("%s (flipped)"), a) : g_strdup (a);
      break;
    case CREASE_RESULT_SECOND:
      self->description = self->flipped ? g_strdup_printf (_("%s (flipped)"), b) : g_strdup (b);
      break;
    case CREASE_RESULT_WARP:
      self->description = g_strdup (_("Warp only"));
      break;
    case CREASE_RESULT_SPLIT:
      self->description = g_strdup_printf ("%s | %s", a, b);
      break;
    case CREASE_RESULT_DIFFERENCE:
      /* TRANSLATORS: the heat maps of the difference of light, and the method's */
      self->description = g_strdup_printf (_("D_src | D_syn (%s)"), a);
      break;
    default:
      self->description = g_strdup ("");
      break;
    }
}
