/* SPDX-License-Identifier: GPL-3.0-or-later */
/* A region map's painted bounds: the scan, the scan grown by a margin, and the bounds
 * carried through dabs by their rectangles alone, against a scan after each dab. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-labels-log.h"

/* The bounds by the plainest scan. */
static gboolean
reference_bounds (const CreaseLabels *labels, CreaseRect *box)
{
  int x0 = G_MAXINT, y0 = G_MAXINT, x1 = -1, y1 = -1;

  for (int y = 0; y < labels->height; y++)
    for (int x = 0; x < labels->width; x++)
      if (labels->data[y * labels->width + x])
        {
          x0 = MIN (x0, x);
          y0 = MIN (y0, y);
          x1 = MAX (x1, x);
          y1 = MAX (y1, y);
        }
  if (x1 < 0)
    return FALSE;
  *box = (CreaseRect) { x0, y0, x1 - x0 + 1, y1 - y0 + 1 };
  return TRUE;
}

static void
assert_rect (const CreaseRect *a, const CreaseRect *b)
{
  g_assert_cmpint (a->x, ==, b->x);
  g_assert_cmpint (a->y, ==, b->y);
  g_assert_cmpint (a->width, ==, b->width);
  g_assert_cmpint (a->height, ==, b->height);
}

/* Single pixels on and off a word's boundary, at the first and last columns. */
static void
test_bounds_scan (void)
{
  static const int spots[][2] = { { 0, 3 }, { 36, 0 }, { 7, 9 }, { 8, 5 }, { 36, 11 }, { 15, 6 } };
  CreaseLabels *labels = crease_labels_new (37, 12);
  CreaseRect box = { 0 }, expected = { 0 };

  g_assert_false (crease_labels_bounds (labels, &box));
  for (guint k = 0; k < G_N_ELEMENTS (spots); k++)
    {
      memset (labels->data, 0, 37 * 12);
      labels->data[spots[k][1] * 37 + spots[k][0]] = 2;
      g_assert_true (crease_labels_bounds (labels, &box));
      g_assert_true (reference_bounds (labels, &expected));
      assert_rect (&box, &expected);
    }
  crease_labels_free (labels);
}

/* The bounds grown by a margin: cut at the map's edges, whole inside it. */
static void
test_bounds_grown (void)
{
  CreaseLabels *labels = crease_labels_new (20, 10);
  CreaseRect box = { 0 };

  g_assert_false (crease_labels_bounds_grown (labels, 2, &box));
  labels->data[1 * 20 + 1] = labels->data[2 * 20 + 3] = 1;
  g_assert_true (crease_labels_bounds_grown (labels, 2, &box));
  assert_rect (&box, &(CreaseRect) { 0, 0, 6, 5 });
  memset (labels->data, 0, 20 * 10);
  labels->data[5 * 20 + 10] = 3;
  g_assert_true (crease_labels_bounds_grown (labels, 2, &box));
  assert_rect (&box, &(CreaseRect) { 8, 3, 5, 5 });
  labels->data[9 * 20 + 19] = 3;
  g_assert_true (crease_labels_bounds_grown (labels, 0, &box));
  assert_rect (&box, &(CreaseRect) { 10, 5, 10, 5 });
  g_assert_true (crease_labels_bounds_grown (labels, 3, &box));
  assert_rect (&box, &(CreaseRect) { 7, 2, 13, 8 });
  crease_labels_free (labels);
}

/* Random paint and erase dabs, some wiping the map's extreme pixels: the bounds carried by
 * each dab's rectangle equal a scan whenever the rectangle can tell, and it can for every
 * paint dab. */
static void
test_bounds_after (void)
{
  g_autoptr (GRand) rand = g_rand_new_with_seed (7);
  CreaseLabels *now = crease_labels_new (120, 90), *before;
  CreaseRect bounds = { 0, 0, 0, 0 }, scanned;
  int refused = 0, erase_told = 0;

  for (int k = 0; k < 600; k++)
    {
      double cx = g_rand_double_range (rand, -5, 125), cy = g_rand_double_range (rand, -5, 95);
      double r = g_rand_double_range (rand, 0.5, 9);
      guint8 value = g_rand_int_range (rand, 0, 3) ? (guint8) g_rand_int_range (rand, 1, 4) : 0;
      int x0 = MAX (0, (int) floor (cx - r)), y0 = MAX (0, (int) floor (cy - r));
      int x1 = MIN (now->width - 1, (int) ceil (cx + r)), y1 = MIN (now->height - 1, (int) ceil (cy + r));
      CreaseRect box;

      /* Now and then the whole map erased but for one pixel, and that pixel erased next. */
      if (k % 97 == 96)
        {
          memset (now->data, 0, 120 * 90);
          now->data[45 * 120 + 60] = 1;
          g_assert_true (crease_labels_bounds (now, &bounds));
          cx = 60, cy = 45, r = 1, value = 0;
          x0 = 59, y0 = 44, x1 = 61, y1 = 46;
        }
      if (x0 > x1 || y0 > y1)
        continue;
      before = crease_labels_copy (now);
      for (int y = y0; y <= y1; y++)
        for (int x = x0; x <= x1; x++)
          if (hypot (x - cx, y - cy) <= r)
            now->data[y * now->width + x] = value;
      box = (CreaseRect) { x0, y0, x1 - x0 + 1, y1 - y0 + 1 };
      if (crease_labels_bounds_after (before, now, &box, &bounds, &bounds))
        {
          if (!reference_bounds (now, &scanned))
            scanned = (CreaseRect) { 0, 0, 0, 0 };
          assert_rect (&bounds, &scanned);
          erase_told += value == 0;
        }
      else
        {
          g_assert_cmpint (value, ==, 0);
          refused++;
          if (!crease_labels_bounds (now, &bounds))
            bounds = (CreaseRect) { 0, 0, 0, 0 };
        }
      crease_labels_free (before);
    }
  g_test_message ("%d erases told by their rectangle, %d refused", erase_told, refused);
  /* Both ways happen: the test reaches the erase that takes an edge's last pixels. */
  g_assert_cmpint (refused, >, 0);
  g_assert_cmpint (erase_told, >, 0);
  crease_labels_free (now);
}

/* crease_labels_diff against a plain scan: random changes, some within one 8-byte word,
 * some across the map's last partial word. */
static void
test_diff (void)
{
  GRand *rand = g_rand_new_with_seed (7);

  for (int k = 0; k < 200; k++)
    {
      int w = g_rand_int_range (rand, 1, 40), h = g_rand_int_range (rand, 1, 30);
      CreaseLabels *a = crease_labels_new (w, h), *b;
      gboolean in[CREASE_MAX_REGIONS] = { FALSE }, want[CREASE_MAX_REGIONS] = { FALSE };
      CreaseBox box, ref = { G_MAXINT, G_MAXINT, -1, -1 };
      int changes = g_rand_int_range (rand, 0, 4);

      for (int i = 0; i < w * h; i++)
        a->data[i] = (guint8) g_rand_int_range (rand, 0, 4);
      b = crease_labels_copy (a);
      for (int c = 0; c < changes; c++)
        {
          int i = g_rand_int_range (rand, 0, w * h), x = i % w, y = i / w;
          guint8 v = (guint8) g_rand_int_range (rand, 0, 6);

          if (v == a->data[i])
            continue;
          b->data[i] = v;
          want[a->data[i]] = want[v] = TRUE;
          ref.x0 = MIN (ref.x0, x), ref.y0 = MIN (ref.y0, y);
          ref.x1 = MAX (ref.x1, x), ref.y1 = MAX (ref.y1, y);
        }
      want[0] = FALSE;
      box = crease_labels_diff (a, b, in);
      g_assert_cmpint (crease_box_empty (&box), ==, crease_box_empty (&ref));
      if (!crease_box_empty (&ref))
        {
          g_assert_cmpint (box.x0, ==, ref.x0);
          g_assert_cmpint (box.y0, ==, ref.y0);
          g_assert_cmpint (box.x1, ==, ref.x1);
          g_assert_cmpint (box.y1, ==, ref.y1);
        }
      g_assert_cmpmem (in, sizeof in, want, sizeof want);
      box = crease_labels_diff (b, a, NULL);
      g_assert_cmpint (crease_box_area (&box), ==, crease_box_area (&ref));
      crease_labels_free (a);
      crease_labels_free (b);
    }
  g_rand_free (rand);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/labels-log/bounds-scan", test_bounds_scan);
  g_test_add_func ("/labels-log/bounds-after", test_bounds_after);
  g_test_add_func ("/labels-log/bounds-grown", test_bounds_grown);
  g_test_add_func ("/labels-log/diff", test_diff);
  return g_test_run ();
}
