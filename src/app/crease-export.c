/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Export: result image, JSON report, and the Fig. 7-style comparison sheet (cairo + pango;
 * PNG, PDF, SVG). */
#include "config.h"

#include <glib/gi18n.h>
#include <math.h>
#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <pango/pangocairo.h>
#include <string.h>

#include "crease-error.h"
#include "crease-heat.h"
#include "crease-export.h"
#include "crease-palette.h"
#include "crease-report.h"

static guint8
to_byte (float v)
{
  return (guint8) CLAMP (lroundf (v), 0, 255);
}

/* An RGB image (or a 1-channel one, as grey) as an opaque ARGB32 surface. */
static cairo_surface_t *
surface_from_image (const CreaseImage *image)
{
  cairo_surface_t *s = cairo_image_surface_create (CAIRO_FORMAT_RGB24, image->width, image->height);
  int stride = cairo_image_surface_get_stride (s);
  guint8 *data = cairo_image_surface_get_data (s);
  const float *r = crease_image_plane (image, 0);
  const float *g = crease_image_plane (image, image->channels == 3 ? 1 : 0);
  const float *b = crease_image_plane (image, image->channels == 3 ? 2 : 0);

  cairo_surface_flush (s);
  for (int y = 0; y < image->height; y++)
    {
      guint32 *row = (guint32 *) (data + (gsize) y * stride);

      for (int x = 0; x < image->width; x++)
        {
          gsize i = (gsize) y * image->width + x;

          row[x] = 0xff000000u | (guint32) to_byte (r[i]) << 16
                   | (guint32) to_byte (g[i]) << 8 | to_byte (b[i]);
        }
    }
  cairo_surface_mark_dirty (s);
  return s;
}

static int
compare_floats (const float *a, const float *b)
{
  return (*a > *b) - (*a < *b);
}

/* The sheet (doc/algorithm.md §7 for its figures): a title, then rows of panels cut to the
 * face box of the result at full resolution, each with a caption:
 *   source expression | target neutral | DaWF          | ERI
 *   D_src (regions)   | D_syn (DaWF)   | D_syn (ERI)   | colour bar
 * and, with a zoom region, 100 % crops of that region: target neutral | DaWF | ERI. */

#define FACE_MARGIN 0.2    /* of the landmarks' box, on each side */

static double
font_px (const CreaseSheetLayout *l)
{
  return MAX (14.0, l->cell_width / 30.0);
}

/* The box of @lm widened by FACE_MARGIN, inside a @width x @height image; the whole image
 * without landmarks (aligned mode). */
static void
face_box (const CreaseLandmarks *lm, int width, int height, cairo_rectangle_int_t *box)
{
  double x0, y0, x1, y1, mx, my;

  if (lm == NULL || lm->n == 0)
    {
      *box = (cairo_rectangle_int_t) { 0, 0, width, height };
      return;
    }
  crease_points_bounds (lm->points, lm->n, &x0, &y0, &x1, &y1);
  mx = FACE_MARGIN * (x1 - x0);
  my = FACE_MARGIN * (y1 - y0);
  box->x = CLAMP ((int) floor (x0 - mx), 0, width - 1);
  box->y = CLAMP ((int) floor (y0 - 1.5 * my), 0, height - 1);   /* the forehead */
  box->width = CLAMP ((int) ceil (x1 + mx), box->x + 1, width) - box->x;
  box->height = CLAMP ((int) ceil (y1 + my), box->y + 1, height) - box->y;
}

/* The sheet is laid out on F_tn's frame, the result's te grid at (frame_x, frame_y) in
 * it: its size (the te grid's for a result that gives none). */
static void
frame_size (const CreaseResult *r, int *width, int *height)
{
  *width = r->frame_width > 0 ? r->frame_width : r->width;
  *height = r->frame_height > 0 ? r->frame_height : r->height;
}

/* The regions' boxes on the frame; FALSE without a region map. */
static gboolean
frame_boxes (const CreaseResult *result, CreaseBox boxes[CREASE_MAX_REGIONS])
{
  if (result->labels == NULL)
    return FALSE;
  crease_labels_boxes (result->labels, boxes, NULL);
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (!crease_box_empty (&boxes[r]))
      {
        boxes[r].x0 += result->frame_x;
        boxes[r].x1 += result->frame_x;
        boxes[r].y0 += result->frame_y;
        boxes[r].y1 += result->frame_y;
      }
  return TRUE;
}

/* The bounding box of region @r on the frame, widened by a quarter; FALSE when the
 * region is empty. */
static gboolean
region_box (const CreaseResult *result, int r, cairo_rectangle_int_t *box)
{
  CreaseBox boxes[CREASE_MAX_REGIONS];
  int x0, y0, x1, y1, mx, my, width, height;

  if (r <= 0 || r >= CREASE_MAX_REGIONS || !frame_boxes (result, boxes)
      || crease_box_empty (&boxes[r]))
    return FALSE;
  frame_size (result, &width, &height);
  x0 = boxes[r].x0;
  y0 = boxes[r].y0;
  x1 = boxes[r].x1;
  y1 = boxes[r].y1;
  mx = MAX (8, (x1 - x0) / 4);
  my = MAX (8, (y1 - y0) / 4);
  box->x = MAX (0, x0 - mx);
  box->y = MAX (0, y0 - my);
  box->width = MIN (width, x1 + 1 + mx) - box->x;
  box->height = MIN (height, y1 + 1 + my) - box->y;
  return TRUE;
}

/* The regions' bounding box widened by 8 px, within @face: the difference maps are 0
 * (white) elsewhere. @face itself when no region is painted. */
static void
content_box (const CreaseResult *result, const cairo_rectangle_int_t *face,
             cairo_rectangle_int_t *box)
{
  CreaseBox boxes[CREASE_MAX_REGIONS];
  int x0 = G_MAXINT, y0 = G_MAXINT, x1 = -1, y1 = -1;

  *box = *face;
  if (!frame_boxes (result, boxes))
    return;
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (!crease_box_empty (&boxes[r]))
      {
        x0 = MIN (x0, boxes[r].x0);
        y0 = MIN (y0, boxes[r].y0);
        x1 = MAX (x1, boxes[r].x1);
        y1 = MAX (y1, boxes[r].y1);
      }
  x0 = MAX (x0 - 8, face->x);
  y0 = MAX (y0 - 8, face->y);
  x1 = MIN (x1 + 8, face->x + face->width - 1);
  y1 = MIN (y1 + 8, face->y + face->height - 1);
  if (x1 < x0 || y1 < y0)
    return;
  *box = (cairo_rectangle_int_t) { x0, y0, x1 - x0 + 1, y1 - y0 + 1 };
}

gboolean
crease_export_sheet_has_four (const CreaseResult *r)
{
  return r->dawf && r->eri && r->vtc && r->md && r->d_syn_dawf && r->d_syn_eri
         && r->d_syn_vtc && r->d_syn_md;
}

void
crease_export_sheet_layout (const CreaseSheet *sheet, CreaseSheetLayout *l)
{
  const CreaseResult *result = sheet->result;
  int gap, caption, title, width, height;

  memset (l, 0, sizeof *l);
  frame_size (result, &width, &height);
  face_box (result->landmarks_te, width, height, &l->face);
  l->cell_width = l->face.width;
  l->cell_height = l->face.height;
  gap = (int) lround (font_px (l));
  caption = (int) lround (3.2 * font_px (l));
  title = sheet->no_title ? gap : (int) lround (3 * font_px (l));
  l->has_zoom = region_box (result, sheet->zoom_region, &l->zoom);
  if (l->has_zoom)
    {
      /* At least two thirds of a cell: a small region's crop is too small to see. */
      int w = MIN (width, MAX (l->zoom.width, l->cell_width * 2 / 3));
      int h = MIN (height, MAX (l->zoom.height, l->cell_height * 2 / 3));

      l->zoom.x = CLAMP (l->zoom.x + l->zoom.width / 2 - w / 2, 0, width - w);
      l->zoom.y = CLAMP (l->zoom.y + l->zoom.height / 2 - h / 2, 0, height - h);
      l->zoom.width = w;
      l->zoom.height = h;
    }
  l->columns = crease_export_sheet_has_four (result) ? 6 : 4;
  content_box (result, &l->face, &l->content);
  l->n_panels = 2 * l->columns + (l->has_zoom ? l->columns - 1 : 0);
  for (int i = 0; i < l->n_panels; i++)
    {
      int row = i / l->columns, col = i % l->columns;
      cairo_rectangle_int_t *p = &l->panel[i];

      p->x = gap + col * (l->cell_width + gap);
      p->y = title + row * (l->cell_height + caption + gap);
      p->width = l->cell_width;
      p->height = l->cell_height;
      if (row == 1)
        {
          /* The difference maps cut to the regions, at full resolution. */
          p->width = col == (l->columns == 6 ? 1 : 3) ? l->cell_width : l->content.width;
          p->height = l->content.height;
        }
      if (row == 2)
        {
          /* The zoom row: at 1:1 (100 %), never larger than a cell, under the cells. */
          p->y = title + l->cell_height + l->content.height + 2 * (caption + gap);
          p->width = MIN (l->zoom.width, l->cell_width);
          p->height = MIN (l->zoom.height, l->cell_height);
        }
    }
  l->width = l->columns * l->cell_width + (l->columns + 1) * gap;
  l->height = title + l->cell_height + l->content.height + 2 * (caption + gap)
              + (l->has_zoom ? l->panel[2 * l->columns].height + caption + gap : 0);
}

/* @image cut to @crop (in its own pixels) and fitted (aspect kept, centred) into @rect. */
static void
draw_panel (cairo_t *cr, cairo_surface_t *image, const cairo_rectangle_int_t *crop,
            const cairo_rectangle_int_t *rect)
{
  double scale = MIN ((double) rect->width / crop->width, (double) rect->height / crop->height);
  double ox = rect->x + (rect->width - crop->width * scale) / 2;
  double oy = rect->y + (rect->height - crop->height * scale) / 2;

  cairo_save (cr);
  cairo_rectangle (cr, ox, oy, crop->width * scale, crop->height * scale);
  cairo_clip (cr);
  cairo_translate (cr, ox, oy);
  cairo_scale (cr, scale, scale);
  cairo_set_source_surface (cr, image, -crop->x, -crop->y);
  cairo_pattern_set_filter (cairo_get_source (cr), scale == 1 ? CAIRO_FILTER_NEAREST : CAIRO_FILTER_GOOD);
  cairo_paint (cr);
  cairo_restore (cr);
  cairo_surface_destroy (image);
}

/* What @rect's panel reads of the frame: @crop, widened by the filter's reach when it is
 * scaled, within the @width × @height frame. */
static void
source_box (const cairo_rectangle_int_t *crop, const cairo_rectangle_int_t *rect, int width,
            int height, cairo_rectangle_int_t *box)
{
  double scale = MIN ((double) rect->width / crop->width, (double) rect->height / crop->height);
  int m = scale == 1 ? 0 : (int) ceil (2 / MIN (scale, 1.0)) + 2;

  box->x = MAX (0, crop->x - m);
  box->y = MAX (0, crop->y - m);
  box->width = MIN (width, crop->x + crop->width + m) - box->x;
  box->height = MIN (height, crop->y + crop->height + m) - box->y;
}

/* Returns (transfer full) the pixels of @box of a frame, as floats: @frame's (NULL: 0 in
 * one channel), with @patch (nullable, as many channels) pasted at (@px, @py). */
static CreaseImage *
cut (const CreaseImage *frame, const CreaseImage *patch, int px, int py,
     const cairo_rectangle_int_t *box)
{
  int channels = frame ? frame->channels : patch->channels;
  CreaseImage *out = crease_image_new (box->width, box->height, channels);
  g_autofree guint8 *row = NULL;
  int x0, x1, y0, y1;

  if (frame != NULL && crease_image_is_compact (frame))
    row = g_malloc ((gsize) 3 * frame->width);
  for (int y = 0; frame != NULL && y < box->height; y++)
    for (int c = 0; c < channels; c++)
      {
        float *o = crease_image_plane (out, c) + (gsize) y * box->width;

        if (row != NULL && c == 0)
          crease_image_get_row (frame, box->y + y, row);
        if (row != NULL)
          for (int x = 0; x < box->width; x++)
            o[x] = row[3 * (box->x + x) + c];
        else
          memcpy (o, crease_image_plane (frame, c) + (gsize) (box->y + y) * frame->width + box->x,
                  (gsize) box->width * sizeof (float));
      }
  if (patch == NULL)
    return out;
  x0 = MAX (box->x, px);
  y0 = MAX (box->y, py);
  x1 = MIN (box->x + box->width, px + patch->width);
  y1 = MIN (box->y + box->height, py + patch->height);
  for (int c = 0; c < channels && x0 < x1; c++)
    for (int y = y0; y < y1; y++)
      memcpy (crease_image_plane (out, c) + (gsize) (y - box->y) * box->width + (x0 - box->x),
              crease_image_plane (patch, c) + (gsize) (y - py) * patch->width + (x0 - px),
              (gsize) (x1 - x0) * sizeof (float));
  return out;
}

/* @image cut to @crop of the frame and fitted into @rect: one of the result's te-grid
 * images (RGB pasted into F_tn, a difference map, @heat, into 0), or with a NULL
 * @result a photo, its own frame. Only what the panel shows is converted. */
static void
draw_cut (cairo_t *cr, const CreaseResult *result, const CreaseImage *image, gboolean heat,
          double scale, const cairo_rectangle_int_t *crop, const cairo_rectangle_int_t *rect)
{
  g_autoptr (CreaseImage) part = NULL;
  cairo_rectangle_int_t box, in;
  int width = image->width, height = image->height;

  if (result != NULL)
    frame_size (result, &width, &height);
  source_box (crop, rect, width, height, &box);
  if (result == NULL)
    part = cut (image, NULL, 0, 0, &box);
  else
    part = cut (heat ? NULL : result->target, image, result->frame_x, result->frame_y, &box);
  in = (cairo_rectangle_int_t) { crop->x - box.x, crop->y - box.y, crop->width, crop->height };
  draw_panel (cr, heat ? crease_surface_heat (part, scale) : surface_from_image (part), &in, rect);
}

static void
draw_image (cairo_t *cr, const CreaseResult *result, const CreaseImage *image,
            const cairo_rectangle_int_t *crop, const cairo_rectangle_int_t *rect)
{
  draw_cut (cr, result, image, FALSE, 0, crop, rect);
}

static void
draw_heat (cairo_t *cr, const CreaseResult *result, const CreaseImage *plane, double scale,
           const cairo_rectangle_int_t *crop, const cairo_rectangle_int_t *rect)
{
  draw_cut (cr, result, plane, TRUE, scale, crop, rect);
}

static void
draw_text (cairo_t *cr, const char *markup, int x, int y, int width, double px, PangoAlignment align)
{
  PangoLayout *layout = pango_cairo_create_layout (cr);
  PangoFontDescription *desc = pango_font_description_from_string ("Sans");

  pango_font_description_set_absolute_size (desc, px * PANGO_SCALE);
  pango_layout_set_font_description (layout, desc);
  pango_layout_set_width (layout, width * PANGO_SCALE);
  pango_layout_set_alignment (layout, align);
  pango_layout_set_wrap (layout, PANGO_WRAP_WORD_CHAR);
  pango_layout_set_markup (layout, markup, -1);
  cairo_set_source_rgb (cr, 0, 0, 0);
  cairo_move_to (cr, x, y);
  pango_cairo_show_layout (cr, layout);
  pango_font_description_free (desc);
  g_object_unref (layout);
}

/* @mapped: CorD against the folds mapped, NULL when the detail mapped is all of D_src. */
static char *
cord_caption (const char *title, const CreaseCord *cord, const CreaseCord *cord0,
              const CreaseCord *mapped)
{
  g_autofree char *t = g_markup_escape_text (title, -1);

  if (cord == NULL)
    return g_strdup_printf ("<b>%s</b>", t);
  if (mapped != NULL)
    /* Translators: the figures under a panel of the comparison sheet; the last is CorD
     * against the folds mapped (--detail folds). */
    return g_strdup_printf (_("<b>%s</b>\nCorD %.4f   CorD₀ %.4f   folds %.4f"), t,
                            cord->overall, cord0->overall, mapped->overall);
  /* Translators: the figures under a panel of the comparison sheet. */
  return g_strdup_printf (_("<b>%s</b>\nCorD %.4f   CorD₀ %.4f"), t, cord->overall, cord0->overall);
}

static void
caption (cairo_t *cr, const CreaseSheetLayout *l, int i, char *markup)
{
  const cairo_rectangle_int_t *rect = &l->panel[i];
  gboolean zoom = i >= 2 * l->columns;

  draw_text (cr, markup, rect->x, rect->y + rect->height + font_px (l) / 3,
             zoom ? l->cell_width : rect->width, font_px (l),
             zoom ? PANGO_ALIGN_LEFT : PANGO_ALIGN_CENTER);
  g_free (markup);
}

/* D_src where the regions are (doc/algorithm.md §7: CorD is taken over BM), 0 elsewhere:
 * hair and background misregistration would swamp the map. */
static CreaseImage *
masked (const CreaseImage *plane, const CreaseLabels *labels)
{
  CreaseImage *out = crease_image_copy (plane);

  if (labels == NULL || labels->width != plane->width || labels->height != plane->height)
    return out;
  for (gsize i = 0; i < crease_image_n_pixels (out); i++)
    if (labels->data[i] == 0)
      out->data[i] = 0;
  return out;
}

/* The 99th percentile of |D_src| over the regions, at least 1 grey level; without a
 * region map, over the frame (@outside more pixels of 0 around the te grid). */
static double
region_scale (const CreaseImage *plane, const CreaseLabels *labels, gsize outside)
{
  g_autoptr (GArray) values = g_array_new (FALSE, FALSE, sizeof (float));
  double scale;
  gsize k;

  for (gsize i = 0; i < crease_image_n_pixels (plane); i++)
    if (labels == NULL || labels->data[i] != 0)
      {
        float v = fabsf (plane->data[i]);

        g_array_append_val (values, v);
      }
  if (labels != NULL)
    outside = 0;
  if (values->len + outside == 0)
    return 1;
  g_array_sort (values, (GCompareFunc) compare_floats);
  k = (gsize) floor (0.99 * (values->len + outside - 1));
  scale = k < outside ? 0 : g_array_index (values, float, k - outside);
  return MAX (1.0, scale);
}

/* One colour bar for the three maps: +scale at the top, 0 (white) in the middle. */
static void
draw_colour_bar (cairo_t *cr, const CreaseSheetLayout *l, const cairo_rectangle_int_t *rect,
                 double scale)
{
  int n = 256, bar_w = MAX (16, rect->width / 10), bar_h = rect->height * 3 / 4;
  int bx = rect->x + rect->width / 6, by = rect->y + (rect->height - bar_h) / 2;
  g_autoptr (CreaseImage) ramp = crease_image_new (1, n, 1);
  cairo_surface_t *s;
  double px = font_px (l);
  g_autofree char *top = g_strdup_printf ("+%.0f", scale);
  g_autofree char *bottom = g_strdup_printf ("−%.0f", scale);
  g_autofree char *unit = g_strdup_printf (_("<b>Difference</b>\ngrey levels\n(saturates at ±%.0f,\nthe 99th percentile\nof |D_src|)"), scale);

  for (int i = 0; i < n; i++)
    ramp->data[i] = (float) (scale * (1.0 - 2.0 * i / (n - 1)));
  s = crease_surface_heat (ramp, scale);
  cairo_save (cr);
  cairo_rectangle (cr, bx, by, bar_w, bar_h);
  cairo_clip (cr);
  cairo_translate (cr, bx, by);
  cairo_scale (cr, bar_w, (double) bar_h / n);
  cairo_set_source_surface (cr, s, 0, 0);
  cairo_pattern_set_filter (cairo_get_source (cr), CAIRO_FILTER_BILINEAR);
  cairo_pattern_set_extend (cairo_get_source (cr), CAIRO_EXTEND_PAD);
  cairo_paint (cr);
  cairo_restore (cr);
  cairo_surface_destroy (s);
  cairo_set_source_rgb (cr, 0, 0, 0);
  cairo_set_line_width (cr, 1);
  cairo_rectangle (cr, bx + 0.5, by + 0.5, bar_w - 1, bar_h - 1);
  cairo_stroke (cr);
  for (int k = 0; k < 3; k++)
    {
      double y = by + k * bar_h / 2.0;
      const char *label = k == 0 ? top : k == 1 ? "0" : bottom;

      cairo_move_to (cr, bx + bar_w, y);
      cairo_line_to (cr, bx + bar_w + px / 2, y);
      cairo_stroke (cr);
      draw_text (cr, label, bx + bar_w + px * 0.7, (int) (y - px * 0.7), (int) (px * 6), px,
                 PANGO_ALIGN_LEFT);
    }
  draw_text (cr, unit, bx + bar_w + px * 5, by, rect->x + rect->width - (bx + bar_w + (int) (px * 5)),
             px, PANGO_ALIGN_LEFT);
}

static gboolean
sheet_complete (const CreaseSheet *sheet, GError **error)
{
  const CreaseResult *result = sheet->result;

  if (sheet->source_expression == NULL || sheet->target_neutral == NULL || result == NULL
      || result->dawf == NULL || result->eri == NULL || result->d_src == NULL
      || result->d_syn_dawf == NULL || result->d_syn_eri == NULL)
    {
      g_set_error_literal (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                           _("The comparison sheet needs a complete result with DaWF, ERI "
                             "and their difference maps: wait for the result to finish"));
      return FALSE;
    }
  return TRUE;
}

/* @box grown (about its centre, within the @width × @height image) to the shape of a
 * @cell_w × @cell_h cell, so that it fills the cell with no bars beside it. */
static void
fit_shape (cairo_rectangle_int_t *box, int cell_w, int cell_h, int width, int height)
{
  double want = (double) cell_w / cell_h;
  int w = box->width, h = box->height;

  if ((double) w / h < want)
    w = MIN (width, (int) lround (h * want));
  else
    h = MIN (height, (int) lround (w / want));
  box->x = CLAMP (box->x + box->width / 2 - w / 2, 0, width - w);
  box->y = CLAMP (box->y + box->height / 2 - h / 2, 0, height - h);
  box->width = w;
  box->height = h;
}

/* The paper's Fig. 7 with its four columns, ERI, VTC, MD, DaWF (crease_mappings), after
 * the source expression and the target neutral; D_src and the colour bar under those. */
static void
draw_four (cairo_t *cr, const CreaseSheet *sheet, const CreaseSheetLayout *l,
           const CreaseImage *d_src, double scale)
{
  const CreaseResult *result = sheet->result;
  gboolean folds = result->detail == CREASE_DETAIL_FOLDS;

  draw_heat (cr, result, d_src, scale, &l->content, &l->panel[6]);
  caption (cr, l, 6, cord_caption (_("D_src, in the regions"), NULL, NULL, NULL));
  draw_colour_bar (cr, l, &l->panel[7], scale);
  for (int m = 0; m < CREASE_N_MAPPINGS; m++)
    {
      CreaseImage *rgb, *d_syn;
      const CreaseCord *cord, *cord0;
      const CreaseCord *mapped = folds ? crease_result_cord_mapped (result, crease_mappings[m]) : NULL;
      const char *name = crease_method_label (crease_mappings[m]);
      g_autofree char *d_title = g_strdup_printf (_("D_syn (%s)"), name);

      crease_result_method (result, crease_mappings[m], &rgb, &d_syn, &cord, &cord0);
      draw_image (cr, result, rgb, &l->face, &l->panel[2 + m]);
      draw_heat (cr, result, d_syn, scale, &l->content, &l->panel[8 + m]);
      caption (cr, l, 2 + m, cord_caption (name, cord, cord0, mapped));
      caption (cr, l, 8 + m, cord_caption (d_title, cord, cord0, mapped));
      if (l->has_zoom)
        {
          draw_image (cr, result, rgb, &l->zoom, &l->panel[13 + m]);
          caption (cr, l, 13 + m, g_strdup_printf (_("<b>%s</b>, region %d: CorD %.4f"), name,
                                                   sheet->zoom_region,
                                                   cord->region[sheet->zoom_region]));
        }
    }
  if (l->has_zoom)
    {
      g_autofree char *zoom_title = g_strdup_printf (_("Region %d at 100 %%"), sheet->zoom_region);

      draw_image (cr, NULL, sheet->target_neutral, &l->zoom, &l->panel[12]);
      caption (cr, l, 12, cord_caption (zoom_title, NULL, NULL, NULL));
    }
}

char *
crease_export_sheet_title (const CreaseSheet *sheet)
{
  const CreaseResult *r = sheet->result;
  const char *detail = crease_detail_mode_name (r->detail);
  g_autofree char *how = NULL;
  int width, height;

  frame_size (r, &width, &height);
  /* Translators: how the sheet's results were made, in its title line: the geometry
   * (DaWF, Tent or Motion) and the detail mapped (folds or all), as --geometry and
   * --detail name them. */
  how = r->landmarks_te ? g_strdup_printf (_("geometry %s, detail %s"),
                                           crease_geometry_label (r->geometry), detail)
        /* Translators: the same in aligned mode, which has no geometry. */
        : g_strdup_printf (_("detail %s"), detail);
  if (crease_export_sheet_has_four (r))
    return g_strdup_printf (_("<b>Crease</b>: ERI, VTC, MD and DaWF on a %d×%d target (%s); "
                              "the face at full resolution"), width, height, how);
  return g_strdup_printf (_("<b>Crease</b>: DaWF and ERI on a %d×%d target (%s); the face at "
                            "full resolution"), width, height, how);
}

static void
draw_sheet (cairo_t *cr, const CreaseSheet *sheet, const CreaseSheetLayout *l)
{
  const CreaseResult *result = sheet->result;
  const CreaseImage *se = sheet->source_expression;
  cairo_rectangle_int_t se_box;
  g_autoptr (CreaseImage) d_src = masked (result->d_src, result->labels);
  int frame_w, frame_h;
  double scale;
  g_autofree char *title = NULL;
  g_autofree char *zoom_title = NULL;
  const CreaseCord *mapped_dawf, *mapped_eri;
  gboolean folds;

  frame_size (result, &frame_w, &frame_h);
  scale = region_scale (result->d_src, result->labels,
                        (gsize) frame_w * frame_h - crease_image_n_pixels (result->d_src));
  face_box (sheet->source_landmarks, se->width, se->height, &se_box);
  fit_shape (&se_box, l->cell_width, l->cell_height, se->width, se->height);
  cairo_set_source_rgb (cr, 1, 1, 1);
  cairo_paint (cr);
  if (!sheet->no_title)
    {
      title = crease_export_sheet_title (sheet);
      draw_text (cr, title, l->panel[0].x, (int) (font_px (l) * 0.8), l->width,
                 font_px (l) * 1.3, PANGO_ALIGN_LEFT);
    }
  if (l->columns == 6)
    {
      draw_image (cr, NULL, se, &se_box, &l->panel[0]);
      draw_image (cr, NULL, sheet->target_neutral, &l->face, &l->panel[1]);
      caption (cr, l, 0, cord_caption (_("Source expression"), NULL, NULL, NULL));
      caption (cr, l, 1, cord_caption (_("Target neutral"), NULL, NULL, NULL));
      draw_four (cr, sheet, l, d_src, scale);
      return;
    }

  draw_image (cr, NULL, se, &se_box, &l->panel[0]);
  draw_image (cr, NULL, sheet->target_neutral, &l->face, &l->panel[1]);
  draw_image (cr, result, result->dawf, &l->face, &l->panel[2]);
  draw_image (cr, result, result->eri, &l->face, &l->panel[3]);
  /* One scale for all three maps: the synthesised ones compare with the source's. */
  draw_heat (cr, result, d_src, scale, &l->content, &l->panel[4]);
  draw_heat (cr, result, result->d_syn_dawf, scale, &l->content, &l->panel[5]);
  draw_heat (cr, result, result->d_syn_eri, scale, &l->content, &l->panel[6]);
  draw_colour_bar (cr, l, &l->panel[7], scale);

  folds = result->detail == CREASE_DETAIL_FOLDS;
  mapped_dawf = folds ? &result->cord_mapped_dawf : NULL;
  mapped_eri = folds ? &result->cord_mapped_eri : NULL;
  caption (cr, l, 0, cord_caption (_("Source expression"), NULL, NULL, NULL));
  caption (cr, l, 1, cord_caption (_("Target neutral"), NULL, NULL, NULL));
  caption (cr, l, 2, cord_caption (_("DaWF"), &result->cord_dawf, &result->cord0_dawf,
                                   mapped_dawf));
  caption (cr, l, 3, cord_caption (_("ERI"), &result->cord_eri, &result->cord0_eri,
                                   mapped_eri));
  caption (cr, l, 4, cord_caption (_("D_src, in the regions"), NULL, NULL, NULL));
  caption (cr, l, 5, cord_caption (_("D_syn (DaWF)"), &result->cord_dawf, &result->cord0_dawf,
                                   mapped_dawf));
  caption (cr, l, 6, cord_caption (_("D_syn (ERI)"), &result->cord_eri, &result->cord0_eri,
                                   mapped_eri));
  if (!l->has_zoom)
    return;
  draw_image (cr, NULL, sheet->target_neutral, &l->zoom, &l->panel[8]);
  draw_image (cr, result, result->dawf, &l->zoom, &l->panel[9]);
  draw_image (cr, result, result->eri, &l->zoom, &l->panel[10]);
  zoom_title = g_strdup_printf (_("Region %d at 100 %%"), sheet->zoom_region);
  caption (cr, l, 8, cord_caption (zoom_title, NULL, NULL, NULL));
  caption (cr, l, 9, g_strdup_printf (_("<b>DaWF</b>, region %d: CorD %.4f"), sheet->zoom_region,
                                      result->cord_dawf.region[sheet->zoom_region]));
  caption (cr, l, 10, g_strdup_printf (_("<b>ERI</b>, region %d: CorD %.4f"), sheet->zoom_region,
                                       result->cord_eri.region[sheet->zoom_region]));
}

cairo_surface_t *
crease_export_sheet_render (const CreaseSheet *sheet, GError **error)
{
  CreaseSheetLayout l;
  cairo_surface_t *surface;
  cairo_t *cr;

  g_return_val_if_fail (sheet != NULL, NULL);
  if (!sheet_complete (sheet, error))
    return NULL;
  crease_export_sheet_layout (sheet, &l);
  surface = cairo_image_surface_create (CAIRO_FORMAT_ARGB32, l.width, l.height);
  cr = cairo_create (surface);
  draw_sheet (cr, sheet, &l);
  cairo_destroy (cr);
  cairo_surface_flush (surface);
  return surface;
}

static cairo_status_t
append_bytes (void *closure, const unsigned char *data, unsigned int length)
{
  g_byte_array_append (closure, data, length);
  return CAIRO_STATUS_SUCCESS;
}

/* PDF and SVG pages in points: a quarter point per image pixel (288 dpi), the photos
 * embedded at full resolution, the text as text (cairo embeds the font subsets). */
#define POINTS_PER_PIXEL 0.25

static cairo_status_t
render_vector (const CreaseSheet *sheet, gboolean pdf, GByteArray *bytes)
{
  CreaseSheetLayout l;
  cairo_surface_t *surface;
  cairo_t *cr;
  cairo_status_t status;

  crease_export_sheet_layout (sheet, &l);
  if (pdf)
    surface = cairo_pdf_surface_create_for_stream (append_bytes, bytes, l.width * POINTS_PER_PIXEL,
                                                   l.height * POINTS_PER_PIXEL);
  else
    surface = cairo_svg_surface_create_for_stream (append_bytes, bytes, l.width * POINTS_PER_PIXEL,
                                                   l.height * POINTS_PER_PIXEL);
  cr = cairo_create (surface);
  cairo_scale (cr, POINTS_PER_PIXEL, POINTS_PER_PIXEL);
  draw_sheet (cr, sheet, &l);
  status = cairo_status (cr);
  cairo_destroy (cr);
  cairo_surface_finish (surface);
  if (status == CAIRO_STATUS_SUCCESS)
    status = cairo_surface_status (surface);
  cairo_surface_destroy (surface);
  return status;
}

CreaseSheetFormat
crease_export_sheet_format (const char *path)
{
  g_autofree char *lower = g_ascii_strdown (path, -1);

  if (g_str_has_suffix (lower, ".pdf"))
    return CREASE_SHEET_PDF;
  if (g_str_has_suffix (lower, ".svg"))
    return CREASE_SHEET_SVG;
  if (g_str_has_suffix (lower, ".png"))
    return CREASE_SHEET_PNG;
  return CREASE_SHEET_UNKNOWN;
}

gboolean
crease_export_sheet (const CreaseSheet *sheet, const char *path, GError **error)
{
  CreaseSheetFormat format = crease_export_sheet_format (path);
  g_autoptr (GByteArray) bytes = NULL;
  g_autoptr (GError) local = NULL;
  cairo_status_t status;

  if (format == CREASE_SHEET_UNKNOWN)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_UNSUPPORTED,
                   _("Cannot save %s: the name of a sheet must end in .pdf, .svg or .png"), path);
      return FALSE;
    }
  if (!sheet_complete (sheet, error))
    return FALSE;
  bytes = g_byte_array_new ();
  if (format == CREASE_SHEET_PNG)
    {
      cairo_surface_t *png = crease_export_sheet_render (sheet, error);

      status = cairo_surface_write_to_png_stream (png, append_bytes, bytes);
      cairo_surface_destroy (png);
    }
  else
    status = render_vector (sheet, format == CREASE_SHEET_PDF, bytes);
  if (status != CAIRO_STATUS_SUCCESS)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED, _("Cannot make the sheet %s: %s"),
                   path, cairo_status_to_string (status));
      return FALSE;
    }
  /* g_file_set_contents writes a temporary file and renames it over @path. */
  if (!g_file_set_contents (path, (const char *) bytes->data, bytes->len, &local))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot write %s: %s"), path,
                   local->message);
      return FALSE;
    }
  return TRUE;
}

static const CreaseImage *
method_image (const CreaseResult *result, CreaseMethods method)
{
  CreaseImage *rgb = NULL;

  if (method == CREASE_METHOD_WARP)
    return result->warp;
  crease_result_method (result, method, &rgb, NULL, NULL, NULL);
  return rgb;
}

gboolean
crease_export_result (const CreaseResult *result, CreaseMethods method, const char *path,
                      const char *target_path, GError **error)
{
  const CreaseImage *image;
  g_autofree char *lower = g_ascii_strdown (path, -1);

  g_return_val_if_fail (result != NULL && path != NULL, FALSE);

  image = method_image (result, method);
  if (image == NULL)
    {
      g_set_error_literal (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                           _("There is no such result yet: wait for the result to finish"));
      return FALSE;
    }
  if (!g_str_has_suffix (lower, ".png") && !g_str_has_suffix (lower, ".jpg")
      && !g_str_has_suffix (lower, ".jpeg"))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_UNSUPPORTED,
                   _("Cannot save %s: the name must end in .png, .jpg or .jpeg"), path);
      return FALSE;
    }
  return crease_result_save_from (result, image, path, target_path, error);
}

gboolean
crease_export_report (const CreaseResult *result, CreaseMethods method, const char *path,
                      GError **error)
{
  g_autofree char *json = NULL;
  g_autoptr (GError) local = NULL;

  g_return_val_if_fail (result != NULL && path != NULL, FALSE);

  json = crease_report_to_json (result, method);
  if (!g_file_set_contents (path, json, -1, &local))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot write %s: %s"), path,
                   local->message);
      return FALSE;
    }
  return TRUE;
}
