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
