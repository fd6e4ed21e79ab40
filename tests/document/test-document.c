/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of the edited document: painting, fill, landmarks, parameters, names, undo/redo. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-document.h"
#include "crease-document-project.h"
#include "crease-error.h"

typedef struct {
  CreaseDocument *doc;
  guint changed;
  guint last_what;
} Fixture;

static void
on_changed (CreaseDocument *doc, guint what, Fixture *f)
{
  f->changed++;
  f->last_what = what;
}

static void
fixture_setup (Fixture *f, gconstpointer data)
{
  CreaseInputs in;

  crease_inputs_init (&in);
  for (int r = 0; r < 3; r++)
    in.image[r] = crease_image_new (20, 16, 3);
  f->doc = crease_document_new ();
  crease_document_load (f->doc, &in);
  crease_inputs_clear (&in);
  f->changed = 0;
  g_signal_connect (f->doc, "changed", G_CALLBACK (on_changed), f);
}

static void
fixture_teardown (Fixture *f, gconstpointer data)
{
  g_object_unref (f->doc);
}

static int
count_value (const CreaseLabels *labels, guint8 value)
{
  int n = 0;

  for (gsize i = 0; i < (gsize) labels->width * labels->height; i++)
    n += labels->data[i] == value;
  return n;
}

static void
test_load (Fixture *f, gconstpointer data)
{
  const CreaseLabels *labels = crease_document_get_labels (f->doc);

  /* A source expression without a map gets an empty one of its size. */
  g_assert_nonnull (labels);
  g_assert_cmpint (labels->width, ==, 20);
  g_assert_cmpint (labels->height, ==, 16);
  g_assert_cmpint (count_value (labels, 0), ==, 20 * 16);
  g_assert_false (crease_document_can_undo (f->doc));
  g_assert_cmpfloat (crease_document_get_params (f->doc)->d0, ==, 5.0);
  g_assert_cmpstr (crease_document_get_region_name (f->doc, 3), ==, "Region 3");
}

static void
test_paint_dot (Fixture *f, gconstpointer data)
{
  const CreaseLabels *labels = crease_document_get_labels (f->doc);
  CreasePoint p = { 5, 4 };

  /* Radius 1 around a pixel centre covers it and its 4 neighbours, not the diagonals
   * (distance sqrt 2). */
  crease_document_paint (f->doc, p, p, 1.0, 2);
  g_assert_cmpint (count_value (labels, 2), ==, 5);
  g_assert_cmpint (labels->data[4 * 20 + 5], ==, 2);
  g_assert_cmpint (labels->data[3 * 20 + 5], ==, 2);
  g_assert_cmpint (labels->data[4 * 20 + 6], ==, 2);
  g_assert_cmpint (labels->data[3 * 20 + 6], ==, 0);
  g_assert_cmpuint (f->changed, ==, 1);
  g_assert_cmpuint (f->last_what, ==, CREASE_CHANGE_LABELS);
  g_assert_true (crease_document_can_undo (f->doc));
}

static void
test_paint_segment_brute_force (Fixture *f, gconstpointer data)
{
  const CreaseLabels *labels = crease_document_get_labels (f->doc);
  CreasePoint a = { 2.3, 3.1 }, b = { 15.7, 11.4 };
  double r = 2.2;

  crease_document_paint (f->doc, a, b, r, 1);
  for (int y = 0; y < 16; y++)
    for (int x = 0; x < 20; x++)
      {
        /* Independent check: sample the segment densely. */
        double best = G_MAXDOUBLE;

        for (int k = 0; k <= 10000; k++)
          {
            double t = k / 10000.0;
            double dx = a.x + t * (b.x - a.x) - x, dy = a.y + t * (b.y - a.y) - y;
            best = MIN (best, sqrt (dx * dx + dy * dy));
          }
        if (fabs (best - r) < 1e-3)
          continue;   /* too close to the rim to decide by sampling */
        g_assert_cmpint (labels->data[y * 20 + x], ==, best < r ? 1 : 0);
      }
}

static void
test_paint_undo_redo (Fixture *f, gconstpointer data)
{
  const CreaseLabels *labels = crease_document_get_labels (f->doc);
  g_autoptr (CreaseLabels) painted = NULL;
  CreasePoint a = { 1, 1 }, b = { 18, 1 }, c = { 10, 14 };
  guint64 rev;

  crease_document_paint (f->doc, a, b, 1.5, 3);
  crease_document_begin_group (f->doc);
  crease_document_paint (f->doc, b, c, 1.5, 4);
  crease_document_paint (f->doc, c, c, 3, 4);
  g_assert_false (crease_document_can_redo (f->doc));
  crease_document_end_group (f->doc);
  painted = crease_labels_copy (labels);

  rev = crease_document_get_revision (f->doc);
  /* The group undoes in one step, leaving the first stroke. */
  g_assert_true (crease_document_undo (f->doc));
  g_assert_cmpuint (crease_document_get_revision (f->doc), >, rev);
  g_assert_cmpint (count_value (labels, 4), ==, 0);
  g_assert_cmpint (count_value (labels, 3), >, 0);
  g_assert_true (crease_document_undo (f->doc));
  g_assert_cmpint (count_value (labels, 0), ==, 20 * 16);
  g_assert_false (crease_document_undo (f->doc));

  g_assert_true (crease_document_redo (f->doc));
  g_assert_true (crease_document_redo (f->doc));
  g_assert_true (crease_labels_equal (labels, painted));
  g_assert_false (crease_document_redo (f->doc));

  /* A new edit after an undo drops the redo. */
  crease_document_undo (f->doc);
  crease_document_paint (f->doc, a, a, 1, 5);
  g_assert_false (crease_document_can_redo (f->doc));
}

static void
test_eraser (Fixture *f, gconstpointer data)
{
  const CreaseLabels *labels = crease_document_get_labels (f->doc);
  CreasePoint a = { 10, 8 };

  crease_document_paint (f->doc, a, a, 4, 1);
  g_assert_cmpint (count_value (labels, 1), >, 20);
  crease_document_paint (f->doc, a, a, 10, 0);
  g_assert_cmpint (count_value (labels, 0), ==, 20 * 16);
  crease_document_undo (f->doc);
  g_assert_cmpint (count_value (labels, 1), >, 20);
}

static void
test_fill (Fixture *f, gconstpointer data)
{
  const CreaseLabels *labels = crease_document_get_labels (f->doc);
  CreasePoint p[5] = { { 4, 3 }, { 14, 3 }, { 14, 12 }, { 4, 12 }, { 4, 3 } };

  /* A closed one-pixel outline of region 2, filled inside with 2. */
  crease_document_begin_group (f->doc);
  for (int i = 0; i < 4; i++)
    crease_document_paint (f->doc, p[i], p[i + 1], 0.5, 2);
  crease_document_end_group (f->doc);
  g_assert_cmpint (count_value (labels, 2), ==, 2 * 11 + 2 * 8);

  g_assert_true (crease_document_fill (f->doc, 9, 7, 2));
  for (int y = 0; y < 16; y++)
    for (int x = 0; x < 20; x++)
      {
        gboolean inside = x >= 4 && x <= 14 && y >= 3 && y <= 12;
        g_assert_cmpint (labels->data[y * 20 + x], ==, inside ? 2 : 0);
      }
  /* Filling with the value already there changes nothing. */
  g_assert_false (crease_document_fill (f->doc, 9, 7, 2));
  g_assert_false (crease_document_fill (f->doc, -1, 7, 1));
  crease_document_undo (f->doc);
  g_assert_cmpint (count_value (labels, 2), ==, 2 * 11 + 2 * 8);
}

static CreaseLandmarks *
make_landmarks (double shift)
{
  CreaseLandmarks *lm = crease_landmarks_new (CREASE_N_IBUG);

  for (int i = 0; i < lm->n; i++)
    {
      lm->points[i].x = 2 + (i % 10) + shift;
      lm->points[i].y = 2 + i / 10;
    }
  return lm;
}

static void
test_landmarks_drag (Fixture *f, gconstpointer data)
{
  g_autoptr (CreaseLandmarks) a = make_landmarks (0);
  g_autoptr (CreaseLandmarks) b = make_landmarks (1);
  g_autoptr (CreaseLandmarks) c = make_landmarks (2);

  crease_document_set_landmarks (f->doc, CREASE_ROLE_TN, a);
  /* A drag: many updates, one undo step back to where it started. */
  crease_document_begin_group (f->doc);
  crease_document_set_landmarks (f->doc, CREASE_ROLE_TN, b);
  crease_document_set_landmarks (f->doc, CREASE_ROLE_TN, c);
  crease_document_end_group (f->doc);
  g_assert_cmpuint (f->last_what, ==, CREASE_CHANGE_LANDMARKS);
  g_assert_true (crease_landmarks_equal (crease_document_get_landmarks (f->doc, CREASE_ROLE_TN), c));
  crease_document_undo (f->doc);
  g_assert_true (crease_landmarks_equal (crease_document_get_landmarks (f->doc, CREASE_ROLE_TN), a));
  crease_document_undo (f->doc);
  g_assert_null (crease_document_get_landmarks (f->doc, CREASE_ROLE_TN));
  crease_document_redo (f->doc);
  crease_document_redo (f->doc);
  g_assert_true (crease_landmarks_equal (crease_document_get_landmarks (f->doc, CREASE_ROLE_TN), c));
  g_assert_null (crease_document_get_landmarks (f->doc, CREASE_ROLE_SN));
}

/* doc/algorithm.md §1: a point dragged is marked as placed by hand, and the mark goes and
 * comes back with the drag's undo and redo, as the editor's landmark tool sets it. */
static void
test_landmarks_hand (Fixture *f, gconstpointer data)
{
  g_autoptr (CreaseLandmarks) a = make_landmarks (0);
  g_autoptr (CreaseLandmarks) b = NULL;
  const CreaseLandmarks *now;

  crease_document_set_landmarks (f->doc, CREASE_ROLE_SE, a);
  b = crease_landmarks_copy (a);
  b->points[57].y += 3;
  crease_landmarks_set_hand (b, 57, TRUE);
  crease_document_begin_group (f->doc);
  crease_document_set_landmarks (f->doc, CREASE_ROLE_SE, b);
  crease_document_end_group (f->doc);
  now = crease_document_get_landmarks (f->doc, CREASE_ROLE_SE);
  g_assert_true (crease_landmarks_is_hand (now, 57) && !crease_landmarks_is_hand (now, 56));
  crease_document_undo (f->doc);
  now = crease_document_get_landmarks (f->doc, CREASE_ROLE_SE);
  g_assert_false (crease_landmarks_any_hand (now));
  g_assert_true (crease_landmarks_equal (now, a));
  crease_document_redo (f->doc);
  now = crease_document_get_landmarks (f->doc, CREASE_ROLE_SE);
  g_assert_true (crease_landmarks_is_hand (now, 57));
  g_assert_true (crease_landmarks_equal (now, b));
  /* Letting Crease repair it again is an edit of its own, undone alone. */
  crease_landmarks_set_hand (b, 57, FALSE);
  crease_document_set_landmarks (f->doc, CREASE_ROLE_SE, b);
  g_assert_false (crease_landmarks_any_hand (crease_document_get_landmarks (f->doc, CREASE_ROLE_SE)));
  crease_document_undo (f->doc);
  g_assert_true (crease_landmarks_is_hand (crease_document_get_landmarks (f->doc, CREASE_ROLE_SE), 57));
}

static void
test_params_merge (Fixture *f, gconstpointer data)
{
  CreaseParams p = *crease_document_get_params (f->doc);

  p.d0 = 6;
  crease_document_set_params (f->doc, &p, "d0");
  p.d0 = 7;
  crease_document_set_params (f->doc, &p, "d0");
  p.eri_sigma = 2;
  crease_document_set_params (f->doc, &p, "sigma");
  p.lambda_override[1] = 0.5;
  crease_document_set_params (f->doc, &p, NULL);
  p.lambda_override[1] = 0.7;
  crease_document_set_params (f->doc, &p, NULL);
  g_assert_cmpuint (f->changed, ==, 5);

  crease_document_undo (f->doc);
  g_assert_cmpfloat (crease_document_get_params (f->doc)->lambda_override[1], ==, 0.5);
  crease_document_undo (f->doc);
  g_assert_true (isnan (crease_document_get_params (f->doc)->lambda_override[1]));
  g_assert_cmpfloat (crease_document_get_params (f->doc)->eri_sigma, ==, 2);
  crease_document_undo (f->doc);
  g_assert_cmpfloat (crease_document_get_params (f->doc)->eri_sigma, ==, 1);
  g_assert_cmpfloat (crease_document_get_params (f->doc)->d0, ==, 7);
  /* The two d0 edits were one step. */
  crease_document_undo (f->doc);
  g_assert_cmpfloat (crease_document_get_params (f->doc)->d0, ==, 5);
  g_assert_false (crease_document_can_undo (f->doc));

  /* After an undo, the same tag starts a new step instead of merging into the redone one. */
  crease_document_redo (f->doc);
  p = *crease_document_get_params (f->doc);
  p.d0 = 9;
  crease_document_set_params (f->doc, &p, "d0");
  crease_document_undo (f->doc);
  g_assert_cmpfloat (crease_document_get_params (f->doc)->d0, ==, 7);
}

static void
test_names (Fixture *f, gconstpointer data)
{
  crease_document_set_region_name (f->doc, 2, "left nasolabial");
  g_assert_cmpstr (crease_document_get_region_name (f->doc, 2), ==, "left nasolabial");
  g_assert_cmpuint (f->last_what, ==, CREASE_CHANGE_NAMES);
  crease_document_undo (f->doc);
  g_assert_cmpstr (crease_document_get_region_name (f->doc, 2), ==, "Region 2");
}

static void
test_photo_resize (Fixture *f, gconstpointer data)
{
  g_autoptr (CreaseImage) big = crease_image_new (40, 32, 3);
  g_autoptr (CreaseImage) small = crease_image_new (4, 4, 3);
  CreaseImage *old = crease_document_get_image (f->doc, CREASE_ROLE_SE);
  g_autoptr (CreaseLandmarks) outside = make_landmarks (30);
  g_autoptr (GError) error = NULL;
  const CreaseLabels *labels;
  CreasePoint p = { 5, 5 };

  crease_image_ref (old);
  crease_document_paint (f->doc, p, p, 0, 1);

  /* Landmarks outside the photo: refused, nothing changed. */
  g_assert_false (crease_document_set_photo (f->doc, CREASE_ROLE_TN, small, outside, "x.jpg",
                                             &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_assert_true (crease_document_get_image (f->doc, CREASE_ROLE_TN) != small);

  g_assert_true (crease_document_set_photo (f->doc, CREASE_ROLE_SE, big, NULL, "/tmp/se.png",
                                            NULL));
  labels = crease_document_get_labels (f->doc);
  /* Twice the size: the one painted pixel (5, 5) becomes the 2x2 block at (10..11, 10..11). */
  g_assert_cmpint (labels->width, ==, 40);
  g_assert_cmpint (count_value (labels, 1), ==, 4);
  g_assert_cmpint (labels->data[10 * 40 + 10], ==, 1);
  g_assert_cmpint (labels->data[11 * 40 + 11], ==, 1);
  g_assert_cmpstr (crease_document_get_path (f->doc, CREASE_ROLE_SE), ==, "/tmp/se.png");

  crease_document_undo (f->doc);
  labels = crease_document_get_labels (f->doc);
  g_assert_true (crease_document_get_image (f->doc, CREASE_ROLE_SE) == old);
  g_assert_cmpint (labels->width, ==, 20);
  g_assert_cmpint (labels->data[5 * 20 + 5], ==, 1);
  g_assert_null (crease_document_get_path (f->doc, CREASE_ROLE_SE));
  crease_image_unref (old);
}

static void
test_set_labels (Fixture *f, gconstpointer data)
{
  g_autoptr (CreaseLabels) map = crease_labels_new (20, 16);
  g_autoptr (CreaseLabels) wrong = crease_labels_new (10, 16);
  g_autoptr (GError) error = NULL;
  CreasePoint p = { 3, 3 };

  map->data[7 * 20 + 9] = 5;
  crease_document_paint (f->doc, p, p, 0, 1);
  g_assert_false (crease_document_set_labels (f->doc, wrong, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_SIZE_MISMATCH);
  g_assert_true (crease_document_set_labels (f->doc, map, NULL));
  g_assert_true (crease_labels_equal (crease_document_get_labels (f->doc), map));
  /* Undo gives back the painted map, a second undo the empty one. */
  crease_document_undo (f->doc);
  g_assert_cmpint (crease_document_get_labels (f->doc)->data[3 * 20 + 3], ==, 1);
  g_assert_cmpint (crease_document_get_labels (f->doc)->data[7 * 20 + 9], ==, 0);
  crease_document_undo (f->doc);
  g_assert_cmpint (count_value (crease_document_get_labels (f->doc), 0), ==, 20 * 16);
  crease_document_redo (f->doc);
  crease_document_redo (f->doc);
  g_assert_true (crease_labels_equal (crease_document_get_labels (f->doc), map));
}

static guint64
stamp (Fixture *f)
{
  return crease_document_get_inputs (f->doc)->labels_stamp;
}

/* The worker and the pipeline take an unchanged stamp for an unchanged map and skip
 * comparing it: every change of the map, undo and redo included, needs a new one. */
static void
test_labels_stamp (Fixture *f, gconstpointer data)
{
  g_autoptr (CreaseLandmarks) a = make_landmarks (0);
  CreaseParams p = *crease_document_get_params (f->doc);
  CreasePoint dot = { 5, 5 };
  guint64 before = stamp (f), painted;

  g_assert_cmpuint (before, !=, 0);
  crease_document_set_landmarks (f->doc, CREASE_ROLE_SE, a);
  p.d0 = 6;
  crease_document_set_params (f->doc, &p, NULL);
  g_assert_cmpuint (stamp (f), ==, before);
  crease_document_paint (f->doc, dot, dot, 1, 2);
  painted = stamp (f);
  g_assert_cmpuint (painted, !=, before);
  g_assert_true (crease_document_fill (f->doc, 15, 12, 3));
  g_assert_cmpuint (stamp (f), !=, painted);
  painted = stamp (f);
  g_assert_true (crease_document_undo (f->doc));
  g_assert_cmpuint (stamp (f), !=, painted);
  painted = stamp (f);
  g_assert_true (crease_document_redo (f->doc));
  g_assert_cmpuint (stamp (f), !=, painted);
  painted = stamp (f);
  /* Undoing the parameters or landmarks leaves the map and its stamp. */
  crease_document_set_landmarks (f->doc, CREASE_ROLE_SE, NULL);
  p.d0 = 7;
  crease_document_set_params (f->doc, &p, NULL);
  g_assert_true (crease_document_undo (f->doc));
  g_assert_true (crease_document_undo (f->doc));
  g_assert_cmpuint (stamp (f), ==, painted);
}

/* A copy of the map at @from brought to the document's map by the rectangle the log
 * names: whenever the log answers, the copy is the map exactly. */
static gboolean
catch_up (Fixture *f, CreaseLabels *copy, guint64 from)
{
  const CreaseInputs *in = crease_document_get_inputs (f->doc);
  CreaseRect box;

  if (!crease_labels_log_since (in->labels_log, from, in->labels_stamp, &box))
    return FALSE;
  if (box.width > 0)
    crease_labels_copy_rect (copy, in->labels, &box);
  g_assert_true (crease_labels_equal (copy, in->labels));
  return TRUE;
}

/* The log of the map's changes: a dab, a fill, undo and redo are told by their
 * rectangles, a new map is not (the whole map is sent again). */
static void
test_labels_log (Fixture *f, gconstpointer data)
{
  const CreaseInputs *in = crease_document_get_inputs (f->doc);
  g_autoptr (CreaseLabels) start = crease_labels_copy (in->labels);
  g_autoptr (CreaseLabels) copy = crease_labels_copy (in->labels);
  g_autoptr (CreaseLabels) map = crease_labels_new (20, 16);
  guint64 first = stamp (f), mid;
  CreaseRect box;

  crease_document_begin_group (f->doc);
  crease_document_paint (f->doc, (CreasePoint) { 4, 4 }, (CreasePoint) { 9, 5 }, 1.5, 2);
  crease_document_paint (f->doc, (CreasePoint) { 9, 5 }, (CreasePoint) { 12, 9 }, 1.5, 2);
  crease_document_end_group (f->doc);
  g_assert_true (catch_up (f, copy, first));
  /* Only the stroke's own box, not the map. */
  g_assert_true (crease_labels_log_since (in->labels_log, first, stamp (f), &box));
  g_assert_cmpint (box.width * box.height, <, 20 * 16 / 2);
  mid = stamp (f);
  g_assert_true (crease_document_fill (f->doc, 0, 0, 3));
  crease_document_paint (f->doc, (CreasePoint) { 2, 12 }, (CreasePoint) { 2, 12 }, 1, 0);
  g_assert_true (crease_document_undo (f->doc));
  g_assert_true (crease_document_undo (f->doc));
  g_assert_true (crease_document_redo (f->doc));
  g_assert_true (catch_up (f, copy, mid));
  crease_labels_free (copy);
  copy = crease_labels_copy (start);
  g_assert_true (catch_up (f, copy, first));
  map->data[7] = 1;
  mid = stamp (f);
  g_assert_true (crease_document_set_labels (f->doc, map, NULL));
  g_assert_false (crease_labels_log_since (in->labels_log, mid, stamp (f), &box));
  g_assert_false (crease_labels_log_since (in->labels_log, first, stamp (f), &box));
  /* Undoing a new map is a whole map too. */
  mid = stamp (f);
  crease_document_paint (f->doc, (CreasePoint) { 3, 3 }, (CreasePoint) { 3, 3 }, 1, 4);
  g_assert_true (crease_document_undo (f->doc));
  g_assert_true (crease_document_undo (f->doc));
  g_assert_false (crease_labels_log_since (in->labels_log, mid, stamp (f), &box));
}

/* Strokes and fills across the tiles the document keeps for undo (a map of several, not
 * a multiple of their size): each undo and redo brings back the map as it was, exactly. */
static void
test_paint_tiles (void)
{
  g_autoptr (CreaseDocument) doc = crease_document_new ();
  g_autoptr (GPtrArray) states = g_ptr_array_new_with_free_func ((GDestroyNotify) crease_labels_free);
  g_autoptr (GRand) rand = g_rand_new_with_seed (7);
  CreaseInputs in;

  crease_inputs_init (&in);
  for (int r = 0; r < 3; r++)
    in.image[r] = crease_image_new (150, 131, 3);
  crease_document_load (doc, &in);
  crease_inputs_clear (&in);
  g_ptr_array_add (states, crease_labels_copy (crease_document_get_labels (doc)));
  for (int step = 0; step < 12; step++)
    {
      crease_document_begin_group (doc);
      for (int k = 0; k < 1 + step % 4; k++)
        {
          CreasePoint a = { g_rand_double_range (rand, -10, 160), g_rand_double_range (rand, -10, 140) };
          CreasePoint b = { a.x + g_rand_double_range (rand, -70, 70),
                            a.y + g_rand_double_range (rand, -70, 70) };
          guint8 value = (guint8) g_rand_int_range (rand, 0, 4);

          int fx = g_rand_int_range (rand, 0, 150), fy = g_rand_int_range (rand, 0, 131);

          if (step % 5 == 4 && k == 0)
            crease_document_fill (doc, fx, fy, value);
          else
            crease_document_paint (doc, a, b, g_rand_double_range (rand, 0, 20), value);
        }
      crease_document_end_group (doc);
      if (!crease_labels_equal (crease_document_get_labels (doc), g_ptr_array_index (states, states->len - 1)))
        g_ptr_array_add (states, crease_labels_copy (crease_document_get_labels (doc)));
    }
  g_assert_cmpuint (states->len, >, 8);
  for (guint i = states->len - 1; i > 0; i--)
    {
      g_assert_true (crease_document_undo (doc));
      g_assert_true (crease_labels_equal (crease_document_get_labels (doc), g_ptr_array_index (states, i - 1)));
    }
  g_assert_false (crease_document_can_undo (doc));
  for (guint i = 1; i < states->len; i++)
    {
      g_assert_true (crease_document_redo (doc));
      g_assert_true (crease_labels_equal (crease_document_get_labels (doc), g_ptr_array_index (states, i)));
    }
}

/* The map is shared, not copied, with a snapshot and an undo step; a dab copies it only
 * while it is shared, and never changes what the other holder sees. */
static void
test_labels_shared (void)
{
  g_autoptr (CreaseDocument) doc = crease_document_new ();
  g_autoptr (CreaseProject) snapshot = NULL;
  g_autoptr (CreaseLabels) kept = NULL, before_map = NULL, map = NULL;
  const guint8 *data;
  CreaseInputs in;

  crease_inputs_init (&in);
  for (int r = 0; r < 3; r++)
    in.image[r] = crease_image_new (200, 150, 3);
  crease_document_load (doc, &in);
  crease_inputs_clear (&in);
  crease_document_paint (doc, (CreasePoint) { 20, 20 }, (CreasePoint) { 60, 30 }, 8, 1);

  /* Not shared: a dab writes in place. */
  data = crease_document_get_labels (doc)->data;
  crease_document_paint (doc, (CreasePoint) { 70, 70 }, (CreasePoint) { 90, 80 }, 6, 2);
  g_assert_true (crease_document_get_labels (doc)->data == data);

  /* A snapshot shares the map... */
  snapshot = crease_document_to_project (doc);
  g_assert_true (snapshot->labels == crease_document_get_labels (doc));
  g_assert_true (crease_labels_is_shared (snapshot->labels));
  kept = crease_labels_copy (snapshot->labels);
  /* ... until a dab, which copies it once and leaves the snapshot as it was. */
  crease_document_paint (doc, (CreasePoint) { 10, 100 }, (CreasePoint) { 150, 120 }, 10, 3);
  g_assert_true (crease_labels_equal (snapshot->labels, kept));
  g_assert_false (crease_labels_equal (crease_document_get_labels (doc), kept));
  g_assert_false (crease_labels_is_shared (snapshot->labels));
  g_assert_false (crease_labels_is_shared (crease_document_get_labels (doc)));
  data = crease_document_get_labels (doc)->data;
  crease_document_paint (doc, (CreasePoint) { 100, 10 }, (CreasePoint) { 120, 20 }, 5, 4);
  g_assert_true (crease_document_get_labels (doc)->data == data);

  /* A new map is the document's alone (its step keeps the map before): painting it
   * copies nothing, and undo and redo bring back each state. */
  before_map = crease_labels_copy (crease_document_get_labels (doc));
  map = crease_labels_new (200, 150);
  memset (map->data + 200 * 40, 5, 200 * 10);
  g_assert_true (crease_document_set_labels (doc, map, NULL));
  g_assert_false (crease_labels_is_shared (crease_document_get_labels (doc)));
  crease_document_fill (doc, 0, 0, 6);
  crease_document_paint (doc, (CreasePoint) { 30, 45 }, (CreasePoint) { 50, 45 }, 4, 0);
  g_assert_true (crease_document_undo (doc));
  g_assert_true (crease_document_undo (doc));
  g_assert_true (crease_labels_equal (crease_document_get_labels (doc), map));
  g_assert_true (crease_document_undo (doc));
  g_assert_true (crease_labels_equal (crease_document_get_labels (doc), before_map));
  g_assert_true (crease_document_redo (doc));
  g_assert_true (crease_labels_equal (crease_document_get_labels (doc), map));
}

/* Opening a source photo and the map beside it, as from the command line: the document
 * keeps the loaded map alone (a dab writes it in place) and no undo record keeps the empty
 * map made for the photo; undo and redo of the first stroke and of the open still work. */
static void
test_open_one_map (void)
{
  g_autoptr (CreaseDocument) doc = crease_document_new ();
  g_autoptr (CreaseImage) se = crease_image_new (200, 150, 3);
  g_autoptr (CreaseLabels) map = crease_labels_new (200, 150);
  g_autoptr (CreaseLabels) empty = NULL, painted = NULL;
  const guint8 *data;

  memset (map->data + 200 * 40, 5, 200 * 10);
  crease_document_begin_group (doc);
  g_assert_true (crease_document_set_photo (doc, CREASE_ROLE_SE, se, NULL, "se.png", NULL));
  empty = crease_labels_ref ((CreaseLabels *) crease_document_get_labels (doc));
  g_assert_true (crease_document_set_labels (doc, map, NULL));
  crease_document_end_group (doc);
  /* Only this test's reference is left to the empty map. */
  g_assert_false (crease_labels_is_shared (empty));
  g_assert_false (crease_labels_is_shared (crease_document_get_labels (doc)));

  data = crease_document_get_labels (doc)->data;
  crease_document_paint (doc, (CreasePoint) { 30, 45 }, (CreasePoint) { 50, 45 }, 4, 2);
  g_assert_true (crease_document_get_labels (doc)->data == data);
  painted = crease_labels_copy (crease_document_get_labels (doc));

  g_assert_true (crease_document_undo (doc));
  g_assert_true (crease_labels_equal (crease_document_get_labels (doc), map));
  g_assert_true (crease_document_undo (doc));
  g_assert_null (crease_document_get_labels (doc));
  g_assert_true (crease_document_redo (doc));
  g_assert_true (crease_labels_equal (crease_document_get_labels (doc), map));
  g_assert_true (crease_document_redo (doc));
  g_assert_true (crease_labels_equal (crease_document_get_labels (doc), painted));
  g_assert_true (crease_document_undo (doc));
  g_assert_true (crease_document_undo (doc));
  g_assert_true (crease_document_redo (doc));
  g_assert_true (crease_labels_equal (crease_document_get_labels (doc), map));
  g_assert_false (crease_labels_is_shared (crease_document_get_labels (doc)));
}

/* Setting a map undone gives back the empty map of the photo's size, made again. */
static void
test_set_labels_empty (Fixture *f, gconstpointer data)
{
  g_autoptr (CreaseLabels) map = crease_labels_new (20, 16);

  map->data[7 * 20 + 9] = 5;
  g_assert_true (crease_document_set_labels (f->doc, map, NULL));
  g_assert_true (crease_document_undo (f->doc));
  g_assert_cmpint (crease_document_get_labels (f->doc)->width, ==, 20);
  g_assert_cmpint (crease_document_get_labels (f->doc)->height, ==, 16);
  g_assert_false (crease_labels_any (crease_document_get_labels (f->doc)));
  g_assert_true (crease_document_redo (f->doc));
  g_assert_true (crease_labels_equal (crease_document_get_labels (f->doc), map));
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
#define ADD(path, func) \
  g_test_add ("/document/" path, Fixture, NULL, fixture_setup, func, fixture_teardown)
  ADD ("load", test_load);
  ADD ("paint-dot", test_paint_dot);
  ADD ("paint-segment", test_paint_segment_brute_force);
  ADD ("paint-undo-redo", test_paint_undo_redo);
  ADD ("eraser", test_eraser);
  ADD ("fill", test_fill);
  ADD ("landmarks-drag", test_landmarks_drag);
  ADD ("landmarks-hand", test_landmarks_hand);
  ADD ("params-merge", test_params_merge);
  ADD ("names", test_names);
  ADD ("photo-resize", test_photo_resize);
  ADD ("set-labels", test_set_labels);
  ADD ("labels-stamp", test_labels_stamp);
  ADD ("labels-log", test_labels_log);
  g_test_add_func ("/document/paint-tiles", test_paint_tiles);
  g_test_add_func ("/document/labels-shared", test_labels_shared);
  g_test_add_func ("/document/open-one-map", test_open_one_map);
  ADD ("set-labels-empty", test_set_labels_empty);
  return g_test_run ();
}
