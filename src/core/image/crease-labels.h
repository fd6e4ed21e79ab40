/* SPDX-License-Identifier: GPL-3.0-or-later */
/* 8-bit region maps: allocation, PNG load/save, bounds, crops, per-region boxes and counts,
 * the checks a map must pass, and the helpers that walk one quickly. */
#pragma once

#include <string.h>

#include "crease-image.h"

G_BEGIN_DECLS

/* Label values 0..255: 0 outside BM, each other value a region. */
#define CREASE_MAX_REGIONS 256

/* An 8-bit region map: 0 = no wrinkle, r = 1..255 a wrinkle region (doc/algorithm.md §5).
 * Reference-counted: a map held by more than one holder (crease_labels_ref()) is
 * read-only for all of them; a holder that writes takes crease_labels_writable() first,
 * which copies the map only when it is shared. */
typedef struct {
  int width;
  int height;
  guint8 *data;     /* data[y * width + x] */
  gint refs;        /* atomic; through crease_labels_ref() and crease_labels_free() only */
} CreaseLabels;

CreaseLabels *crease_labels_new (int width, int height);
/* (transfer full) A map of its own: never shared, so it may be written at once. */
CreaseLabels *crease_labels_copy (const CreaseLabels *labels);
/* Drops a reference; the last frees the map. */
void crease_labels_free (CreaseLabels *labels);
/* (transfer full) Another reference to @labels, now read-only while shared. Safe from
 * any thread, as is dropping it. */
CreaseLabels *crease_labels_ref (CreaseLabels *labels);
/* Whether another holder has a reference to @labels. */
gboolean crease_labels_is_shared (const CreaseLabels *labels);
/* Copy on write: when *@labels is shared, replaces it by a copy of its own (dropping the
 * shared reference). Returns *@labels, which the caller may now write. */
CreaseLabels *crease_labels_writable (CreaseLabels **labels);
gboolean crease_labels_equal (const CreaseLabels *a, const CreaseLabels *b);
/* Loads an 8-bit grey PNG whose value is the region number. An RGB file is accepted only
 * where R = G = B everywhere; otherwise CREASE_ERROR_FORMAT saying so. */
CreaseLabels *crease_labels_load (const char *path, GError **error);
/* The same, of a PNG held in memory; @name is for messages. */
CreaseLabels *crease_labels_load_data (const guint8 *data, gsize len, const char *name,
                                       GError **error);
/* Saves as PNG (grey values replicated to RGB, as gdk-pixbuf writes no grey PNG); atomic. */
gboolean crease_labels_save (const CreaseLabels *labels, const char *path, GError **error);

/* @labels as an 8-bit grey PNG, the grey value the region number. Returns (transfer full)
 * or NULL. */
GByteArray *crease_labels_encode_png (const CreaseLabels *labels, GError **error);

/* Whether any pixel is in a region (non-zero); stops at the first. NULL: FALSE. */
gboolean crease_labels_any (const CreaseLabels *labels);

/* The bounding box of the non-zero labels; FALSE when there are none. */
gboolean crease_labels_bounds (const CreaseLabels *labels, CreaseRect *box);
/* The same box grown by @margin pixels on each side, within the map. */
gboolean crease_labels_bounds_grown (const CreaseLabels *labels, int margin, CreaseRect *box);

/* Returns (transfer full) the labels inside @box. */
CreaseLabels *crease_labels_crop (const CreaseLabels *labels, const CreaseRect *box);

/* Pixel counts per label value; counts[0] is the number of pixels outside BM. */
void crease_labels_histogram (const CreaseLabels *labels, gsize counts[CREASE_MAX_REGIONS]);

/* Fails with CREASE_ERROR_REGIONS when BM is empty ("paint a region first") and
 * CREASE_ERROR_SIZE_MISMATCH when the map is not @width x @height; @what names the map. */
gboolean crease_labels_check (const CreaseLabels *labels, int width, int height,
                              const char *what, GError **error);

/* An inclusive bounding box; empty while x1 < x0. */
typedef struct {
  int x0, y0, x1, y1;
} CreaseBox;

static inline gboolean
crease_box_empty (const CreaseBox *box)
{
  return box->x1 < box->x0;
}

static inline gsize
crease_box_area (const CreaseBox *box)
{
  return crease_box_empty (box) ? 0 : (gsize) (box->x1 - box->x0 + 1) * (box->y1 - box->y0 + 1);
}

/* The box where @a and @b (one size) differ; empty when nowhere. When @in is not NULL, each
 * label either map has there is set TRUE in it (label 0 never). */
CreaseBox crease_labels_diff (const CreaseLabels *a, const CreaseLabels *b,
                              gboolean in[CREASE_MAX_REGIONS]);

/* Index of the first non-zero byte of @row at or after @x, or @width. Most of a region
 * map is 0, so it is skipped eight bytes at a time. */
static inline int
crease_next_nonzero (const guint8 *row, int x, int width)
{
  while (x + 8 <= width)
    {
      guint64 word;

      memcpy (&word, row + x, sizeof word);
      if (word != 0)
        break;
      x += 8;
    }
  while (x < width && row[x] == 0)
    x++;
  return x;
}

/* End (exclusive) of the run of pixels labelled like @row[@x] that starts at @x. */
static inline int
crease_run_end (const guint8 *row, int x, int width)
{
  guint8 r = row[x];

  while (++x < width && row[x] == r)
    ;
  return x;
}

/* The box of every label value 1..255 (boxes[0] is left empty), and in @all (nullable)
 * the box of BM. */
void crease_labels_boxes (const CreaseLabels *labels, CreaseBox boxes[CREASE_MAX_REGIONS],
                          CreaseBox *all);

G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseLabels, crease_labels_free)

G_END_DECLS
