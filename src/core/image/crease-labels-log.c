/* SPDX-License-Identifier: GPL-3.0-or-later */
/* A region map's recent changes as rectangles, and copying a map's rectangle. */
#include "config.h"

#include <string.h>

#include "crease-labels-log.h"

/* Enough for a stroke's dabs between two runs many times over. */
#define LOG_LENGTH 256

typedef struct {
  guint64 stamp;
  CreaseRect box;
} Entry;

struct _CreaseLabelsLog {
  guint64 base;        /* the stamp before entries[0]: a whole-map change, or 0 */
  Entry entries[LOG_LENGTH];
  int n;
};

CreaseLabelsLog *
crease_labels_log_new (void)
{
  return g_new0 (CreaseLabelsLog, 1);
}

void
crease_labels_log_free (CreaseLabelsLog *log)
{
  g_free (log);
}

void
crease_labels_log_add (CreaseLabelsLog *log, guint64 stamp, const CreaseRect *box)
{
  g_return_if_fail (log != NULL && stamp != 0);

  if (box == NULL)
    {
      log->base = stamp;
      log->n = 0;
      return;
    }
  if (log->n == LOG_LENGTH)
    {
      log->base = log->entries[0].stamp;
      memmove (log->entries, log->entries + 1, (LOG_LENGTH - 1) * sizeof (Entry));
      log->n--;
    }
  log->entries[log->n].stamp = stamp;
  log->entries[log->n].box = *box;
  log->n++;
}

static void
rect_union (CreaseRect *acc, const CreaseRect *r)
{
  int x0, y0, x1, y1;

  if (r->width <= 0 || r->height <= 0)
    return;
  if (acc->width <= 0 || acc->height <= 0)
    {
      *acc = *r;
      return;
    }
  x0 = MIN (acc->x, r->x);
  y0 = MIN (acc->y, r->y);
  x1 = MAX (acc->x + acc->width, r->x + r->width);
  y1 = MAX (acc->y + acc->height, r->y + r->height);
  *acc = (CreaseRect) { x0, y0, x1 - x0, y1 - y0 };
}

gboolean
crease_labels_log_since (const CreaseLabelsLog *log, guint64 from, guint64 to, CreaseRect *box)
{
  int i, end;

  *box = (CreaseRect) { 0, 0, 0, 0 };
  if (log == NULL || from == 0 || to == 0)
    return FALSE;
  if (from == to)
    return TRUE;
  for (end = log->n - 1; end >= 0 && log->entries[end].stamp != to; end--)
    ;
  if (end < 0)
    return FALSE;
  for (i = end; i >= 0 && log->entries[i].stamp != from; i--)
    rect_union (box, &log->entries[i].box);
  if (i < 0 && log->base != from)
    return FALSE;
  return TRUE;
}

void
crease_labels_copy_rect (CreaseLabels *dest, const CreaseLabels *src, const CreaseRect *box)
{
  g_return_if_fail (dest->width == src->width && dest->height == src->height);

  for (int y = box->y; y < box->y + box->height; y++)
    memcpy (dest->data + (gsize) y * dest->width + box->x,
            src->data + (gsize) y * src->width + box->x, box->width);
}

void
crease_labels_put (CreaseLabels *dest, const CreaseLabels *patch, const CreaseRect *box)
{
  g_return_if_fail (patch->width == box->width && patch->height == box->height);

  for (int y = 0; y < box->height; y++)
    memcpy (dest->data + (gsize) (box->y + y) * dest->width + box->x,
            patch->data + (gsize) y * patch->width, box->width);
}

gboolean
crease_labels_equal_in (const CreaseLabels *a, const CreaseLabels *b, const CreaseRect *box)
{
  if (a->width != b->width || a->height != b->height)
    return FALSE;
  for (int y = box->y; y < box->y + box->height; y++)
    if (memcmp (a->data + (gsize) y * a->width + box->x,
                b->data + (gsize) y * b->width + box->x, box->width) != 0)
      return FALSE;
  return TRUE;
}

static gboolean
inside (const CreaseRect *box, int x, int y)
{
  return x >= box->x && x < box->x + box->width && y >= box->y && y < box->y + box->height;
}

/* Whether the line from (@x, @y) by (@dx, @dy), @n pixels, has a painted pixel of @map
 * outside @box. */
static gboolean
held_outside (const CreaseLabels *map, const CreaseRect *box, int x, int y, int dx, int dy,
              int n)
{
  for (int i = 0; i < n; i++, x += dx, y += dy)
    if (map->data[(gsize) y * map->width + x] && !inside (box, x, y))
      return TRUE;
  return FALSE;
}

/* Each edge of @b keeps a painted pixel outside @box, where @map is unchanged. */
static gboolean
edges_held (const CreaseLabels *map, const CreaseRect *box, const CreaseRect *b)
{
  int right = b->x + b->width - 1, bottom = b->y + b->height - 1;

  return held_outside (map, box, b->x, b->y, 1, 0, b->width)
         && held_outside (map, box, b->x, bottom, 1, 0, b->width)
         && held_outside (map, box, b->x, b->y, 0, 1, b->height)
         && held_outside (map, box, right, b->y, 0, 1, b->height);
}

static void
add_point (int *x0, int *y0, int *x1, int *y1, int x, int y)
{
  *x0 = MIN (*x0, x);
  *y0 = MIN (*y0, y);
  *x1 = MAX (*x1, x);
  *y1 = MAX (*y1, y);
}

/* @was: the labels of @box before (@stride a row); @outside: the map before, or @now,
 * outside @box. */
static gboolean
bounds_after (const guint8 *was, gsize stride, const CreaseLabels *outside,
              const CreaseLabels *now, const CreaseRect *box, const CreaseRect *bounds,
              CreaseRect *out)
{
  int x0 = G_MAXINT, y0 = G_MAXINT, x1 = -1, y1 = -1;
  gboolean erased = FALSE;

  for (int y = box->y; y < box->y + box->height; y++)
    {
      const guint8 *a = was + (gsize) (y - box->y) * stride;
      const guint8 *b = now->data + (gsize) y * now->width + box->x;

      for (int i = 0; i < box->width; i++)
        {
          erased |= a[i] && !b[i];
          if (b[i])
            add_point (&x0, &y0, &x1, &y1, box->x + i, y);
        }
    }
  /* Painting only adds pixels; after an erase, the old bounds stand if pixels outside
   * @box still reach each of their edges. */
  if (erased && bounds->width > 0 && !edges_held (outside, box, bounds))
    return FALSE;
  if (bounds->width > 0)
    {
      add_point (&x0, &y0, &x1, &y1, bounds->x, bounds->y);
      add_point (&x0, &y0, &x1, &y1, bounds->x + bounds->width - 1,
                 bounds->y + bounds->height - 1);
    }
  *out = x1 < 0 ? (CreaseRect) { 0, 0, 0, 0 } : (CreaseRect) { x0, y0, x1 - x0 + 1, y1 - y0 + 1 };
  return TRUE;
}

gboolean
crease_labels_bounds_after (const CreaseLabels *before, const CreaseLabels *now,
                            const CreaseRect *box, const CreaseRect *bounds, CreaseRect *out)
{
  g_return_val_if_fail (before->width == now->width && before->height == now->height, FALSE);
  return bounds_after (before->data + (gsize) box->y * before->width + box->x, before->width,
                       before, now, box, bounds, out);
}

gboolean
crease_labels_bounds_after_crop (const CreaseLabels *was, const CreaseLabels *now,
                                 const CreaseRect *box, const CreaseRect *bounds,
                                 CreaseRect *out)
{
  g_return_val_if_fail (was->width == box->width && was->height == box->height, FALSE);
  return bounds_after (was->data, was->width, now, now, box, bounds, out);
}

gboolean
crease_labels_equal_crop (const CreaseLabels *was, const CreaseLabels *now,
                          const CreaseRect *box)
{
  g_return_val_if_fail (was->width == box->width && was->height == box->height, FALSE);
  for (int j = 0; j < box->height; j++)
    if (memcmp (was->data + (gsize) j * was->width,
                now->data + (gsize) (box->y + j) * now->width + box->x, box->width) != 0)
      return FALSE;
  return TRUE;
}
