/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Painting the document's region map: brush capsules and flood fill, undone as patches. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-document-private.h"

#define PAINT_TILE 64

void
crease_paint_before_free (PaintBefore *before)
{
  gsize n = (gsize) before->tiles_x * ((before->height + PAINT_TILE - 1) / PAINT_TILE);

  for (gsize i = 0; i < n; i++)
    g_free (before->tiles[i]);
  g_free (before->tiles);
  g_free (before);
}

static PaintBefore *
start_painting (CreaseDocument *doc)
{
  const CreaseLabels *labels = doc->inputs.labels;
  PaintBefore *b = doc->labels_before;

  if (b == NULL)
    {
      b = doc->labels_before = g_new0 (PaintBefore, 1);
      b->width = labels->width;
      b->height = labels->height;
      b->tiles_x = (labels->width + PAINT_TILE - 1) / PAINT_TILE;
      b->tiles = g_new0 (guint8 *, (gsize) b->tiles_x
                                   * ((labels->height + PAINT_TILE - 1) / PAINT_TILE));
    }
  return b;
}

static void
union_box (CreaseRect *box, int x, int y, int w, int h)
{
  int x1, y1;

  if (box->width <= 0)
    {
      *box = (CreaseRect) { x, y, w, h };
      return;
    }
  x1 = MAX (box->x + box->width, x + w);
  y1 = MAX (box->y + box->height, y + h);
  box->x = MIN (box->x, x);
  box->y = MIN (box->y, y);
  box->width = x1 - box->x;
  box->height = y1 - box->y;
}

/* Keeps the tile holding pixel (@x, @y) as it is, before its first write in this step. */
static void
save_tile (PaintBefore *b, const CreaseLabels *labels, int x, int y)
{
  int tx = x / PAINT_TILE, ty = y / PAINT_TILE;
  guint8 **tile = &b->tiles[(gsize) ty * b->tiles_x + tx];
  int x0 = tx * PAINT_TILE, y0 = ty * PAINT_TILE;
  int w = MIN (PAINT_TILE, b->width - x0), h = MIN (PAINT_TILE, b->height - y0);

  if (*tile != NULL)
    return;
  *tile = g_malloc ((gsize) PAINT_TILE * PAINT_TILE);
  for (int j = 0; j < h; j++)
    memcpy (*tile + (gsize) j * PAINT_TILE, labels->data + (gsize) (y0 + j) * b->width + x0, w);
  union_box (&b->box, x0, y0, w, h);
}

static void
save_rect (PaintBefore *b, const CreaseLabels *labels, int x0, int y0, int x1, int y1)
{
  for (int y = y0 - y0 % PAINT_TILE; y <= y1; y += PAINT_TILE)
    for (int x = x0 - x0 % PAINT_TILE; x <= x1; x += PAINT_TILE)
      save_tile (b, labels, x, y);
}

/* The labels before the step from (@x, @y) to the end of its tile's row. */
static const guint8 *
before_at (const PaintBefore *b, const CreaseLabels *now, int x, int y)
{
  const guint8 *tile = b->tiles[(gsize) (y / PAINT_TILE) * b->tiles_x + x / PAINT_TILE];

  if (tile == NULL)
    return now->data + (gsize) y * now->width + x;
  return tile + (gsize) (y % PAINT_TILE) * PAINT_TILE + x % PAINT_TILE;
}

/* The smallest rectangle where the map differs from before the step; FALSE when nowhere.
 * Only written tiles can differ. */
static gboolean
diff_rect (const PaintBefore *b, const CreaseLabels *now, int *x0, int *y0, int *x1, int *y1)
{
  const CreaseRect *box = &b->box;

  *x0 = now->width;
  *y0 = now->height;
  *x1 = *y1 = -1;
  for (int y = box->y; y < box->y + box->height; y++)
    for (int x = box->x; x < box->x + box->width; x += PAINT_TILE)
      {
        const guint8 *was = before_at (b, now, x, y);
        const guint8 *is = now->data + (gsize) y * now->width + x;
        int n = MIN (PAINT_TILE, box->x + box->width - x);

        if (memcmp (was, is, n) == 0)
          continue;
        *y0 = MIN (*y0, y);
        *y1 = y;
        for (int i = 0; i < n; i++)
          if (was[i] != is[i])
            {
              *x0 = MIN (*x0, x + i);
              *x1 = MAX (*x1, x + i);
            }
      }
  return *x1 >= 0;
}

static guint8 *
copy_patch (const PaintBefore *b, const CreaseLabels *labels, int x, int y, int w, int h)
{
  guint8 *patch = g_malloc ((gsize) w * h);

  for (int j = 0; j < h; j++)
    for (int i = 0; i < w; )
      {
        int n = MIN (w - i, PAINT_TILE - (x + i) % PAINT_TILE);
        const guint8 *from = b ? before_at (b, labels, x + i, y + j)
                               : labels->data + (gsize) (y + j) * labels->width + x + i;

        memcpy (patch + (gsize) j * w + i, from, n);
        i += n;
      }
  return patch;
}

void
crease_document_close_painting (CreaseDocument *doc)
{
  PaintBefore *b = doc->labels_before;
  CreaseLabels *now = doc->inputs.labels;
  int x0, y0, x1, y1;

  if (b == NULL)
    return;
  if (now != NULL && now->width == b->width && now->height == b->height
      && diff_rect (b, now, &x0, &y0, &x1, &y1))
    {
      Change *c = g_new0 (Change, 1);

      c->kind = KIND_LABELS;
      c->x = x0;
      c->y = y0;
      c->w = x1 - x0 + 1;
      c->h = y1 - y0 + 1;
      c->patch[0] = copy_patch (b, now, c->x, c->y, c->w, c->h);
      c->patch[1] = copy_patch (NULL, now, c->x, c->y, c->w, c->h);
      g_ptr_array_add (doc->open->changes, c);
    }
  g_clear_pointer (&doc->labels_before, crease_paint_before_free);
}

static double
segment_distance2 (double px, double py, CreasePoint a, CreasePoint b)
{
  double dx = b.x - a.x, dy = b.y - a.y;
  double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((px - a.x) * dx + (py - a.y) * dy) / len2 : 0;
  double qx, qy;

  t = CLAMP (t, 0.0, 1.0);
  qx = a.x + t * dx - px;
  qy = a.y + t * dy - py;
  return qx * qx + qy * qy;
}

void
crease_document_paint (CreaseDocument *doc, CreasePoint from, CreasePoint to, double radius,
                       guint8 value)
{
  CreaseLabels *labels;
  int x0, y0, x1, y1;

  g_return_if_fail (CREASE_IS_DOCUMENT (doc));
  g_return_if_fail (value <= CREASE_DOCUMENT_MAX_REGIONS);

  if (doc->inputs.labels == NULL || !(radius >= 0) || !isfinite (from.x + from.y + to.x + to.y))
    return;
  labels = doc->inputs.labels;
  x0 = MAX ((int) floor (MIN (from.x, to.x) - radius), 0);
  y0 = MAX ((int) floor (MIN (from.y, to.y) - radius), 0);
  x1 = MIN ((int) ceil (MAX (from.x, to.x) + radius), labels->width - 1);
  y1 = MIN ((int) ceil (MAX (from.y, to.y) + radius), labels->height - 1);
  if (x0 > x1 || y0 > y1)
    return;

  crease_document_open_step (doc);
  labels = crease_document_writable_labels (doc);
  save_rect (start_painting (doc), labels, x0, y0, x1, y1);
  for (int y = y0; y <= y1; y++)
    for (int x = x0; x <= x1; x++)
      if (segment_distance2 (x, y, from, to) <= radius * radius)
        labels->data[(gsize) y * labels->width + x] = value;
  crease_document_touch_labels (doc, &(CreaseRect) { x0, y0, x1 - x0 + 1, y1 - y0 + 1 });
  crease_document_emit_changed (doc, CREASE_CHANGE_LABELS);
  crease_document_emit_painted (doc, x0, y0, x1 - x0 + 1, y1 - y0 + 1);
  crease_document_close_step (doc);
}

gboolean
crease_document_fill (CreaseDocument *doc, int x, int y, guint8 value)
{
  CreaseLabels *labels;
  PaintBefore *before;
  g_autoptr (GArray) stack = NULL;
  guint8 target;
  int x0, y0, x1, y1;

  g_return_val_if_fail (CREASE_IS_DOCUMENT (doc), FALSE);
  g_return_val_if_fail (value <= CREASE_DOCUMENT_MAX_REGIONS, FALSE);

  labels = doc->inputs.labels;
  if (labels == NULL || x < 0 || y < 0 || x >= labels->width || y >= labels->height)
    return FALSE;
  target = labels->data[(gsize) y * labels->width + x];
  if (target == value)
    return FALSE;

  crease_document_open_step (doc);
  labels = crease_document_writable_labels (doc);
  before = start_painting (doc);
  x0 = x1 = x;
  y0 = y1 = y;
  stack = g_array_new (FALSE, FALSE, sizeof (gsize));
  {
    gsize seed = (gsize) y * labels->width + x;
    g_array_append_val (stack, seed);
  }
  save_tile (before, labels, x, y);
  labels->data[(gsize) y * labels->width + x] = value;
  while (stack->len > 0)
    {
      gsize i = g_array_index (stack, gsize, stack->len - 1);
      int px = i % labels->width, py = i / labels->width;
      const int nx[4] = { px - 1, px + 1, px, px };
      const int ny[4] = { py, py, py - 1, py + 1 };

      g_array_set_size (stack, stack->len - 1);
      x0 = MIN (x0, px);
      x1 = MAX (x1, px);
      y0 = MIN (y0, py);
      y1 = MAX (y1, py);
      for (int k = 0; k < 4; k++)
        {
          gsize n;

          if (nx[k] < 0 || ny[k] < 0 || nx[k] >= labels->width || ny[k] >= labels->height)
            continue;
          n = (gsize) ny[k] * labels->width + nx[k];
          if (labels->data[n] != target)
            continue;
          save_tile (before, labels, nx[k], ny[k]);
          labels->data[n] = value;
          g_array_append_val (stack, n);
        }
    }
  crease_document_touch_labels (doc, &(CreaseRect) { x0, y0, x1 - x0 + 1, y1 - y0 + 1 });
  crease_document_emit_changed (doc, CREASE_CHANGE_LABELS);
  crease_document_emit_painted (doc, x0, y0, x1 - x0 + 1, y1 - y0 + 1);
  crease_document_close_step (doc);
  return TRUE;
}

