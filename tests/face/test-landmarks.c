/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of crease-landmarks: .pts I/O and its errors, parts, mirror pairs, mean shape. */
#include "config.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <glib/gstdio.h>

#include "crease-error.h"
#include "crease-landmarks.h"
#include "test-util.h"

static char *tmp_dir;

static char *
tmp_path (const char *name)
{
  return g_build_filename (tmp_dir, name, NULL);
}

static CreaseLandmarks *
known_points (int n)
{
  CreaseLandmarks *l = crease_landmarks_new (n);

  for (int i = 0; i < n; i++)
    {
      l->points[i].x = 100.0 + 1.5 * i;      /* exact in binary, so exact after +1 -1 */
      l->points[i].y = 200.25 + 3.0 * i;
    }
  return l;
}

static void
test_new_copy_equal (void)
{
  g_autoptr (CreaseLandmarks) a = crease_landmarks_new (CREASE_N_FULL);
  g_autoptr (CreaseLandmarks) b = NULL;

  g_assert_cmpint (a->n, ==, 79);
  for (int i = 0; i < a->n; i++)
    g_assert_true (a->points[i].x == 0.0 && a->points[i].y == 0.0);
  a->points[78].y = 4.0;
  b = crease_landmarks_copy (a);
  g_assert_true (b->points != a->points);
  g_assert_true (crease_landmarks_equal (a, b));
  b->points[78].y = 4.0000001;
  g_assert_false (crease_landmarks_equal (a, b));
}

/* On disk every coordinate is the pixel coordinate + 1. */
static void
test_pts_round_trip (void)
{
  g_autoptr (CreaseLandmarks) l = known_points (CREASE_N_IBUG);
  g_autoptr (CreaseLandmarks) back = NULL;
  g_autoptr (GError) error = NULL;
  g_autofree char *path = tmp_path ("round.pts");
  g_autofree char *text = NULL;
  g_auto (GStrv) lines = NULL;

  g_assert_true (crease_landmarks_save (l, path, &error));
  g_assert_no_error (error);
  g_file_get_contents (path, &text, NULL, &error);
  g_assert_no_error (error);
  lines = g_strsplit (text, "\n", -1);
  g_assert_cmpstr (lines[0], ==, "version: 1");
  g_assert_cmpstr (lines[1], ==, "n_points: 68");
  g_assert_cmpstr (lines[2], ==, "{");
  for (int i = 0; i < 68; i++)
    {
      double x, y;
      char *end;

      x = g_ascii_strtod (lines[3 + i], &end);
      y = g_ascii_strtod (end, &end);
      g_assert_cmpstr (end, ==, "");
      g_assert_cmpfloat (x, ==, 101.0 + 1.5 * i);
      g_assert_cmpfloat (y, ==, 201.25 + 3.0 * i);
    }
  g_assert_cmpstr (lines[3], ==, "101 201.25");
  g_assert_cmpstr (lines[71], ==, "}");
  g_assert_cmpstr (lines[72], ==, "");
  g_assert_null (lines[73]);

  back = crease_landmarks_load (path, &error);
  g_assert_no_error (error);
  g_assert_true (crease_landmarks_equal (l, back));
}

/* Arbitrary doubles come back to within the rounding of the +1 / -1. */
static void
test_pts_round_trip_full (void)
{
  g_autoptr (CreaseLandmarks) l = crease_landmarks_new (CREASE_N_FULL);
  g_autoptr (CreaseLandmarks) back = NULL;
  g_autoptr (GError) error = NULL;
  g_autofree char *path = tmp_path ("full.pts");
  GRand *rand = g_rand_new_with_seed (7);

  for (int i = 0; i < l->n; i++)
    {
      l->points[i].x = g_rand_double_range (rand, 0, 4000);
      l->points[i].y = g_rand_double_range (rand, 0, 4000);
    }
  g_rand_free (rand);
  g_assert_true (crease_landmarks_save (l, path, &error));
  back = crease_landmarks_load (path, &error);
  g_assert_no_error (error);
  g_assert_cmpint (back->n, ==, 79);
  for (int i = 0; i < l->n; i++)
    {
      g_assert_cmpfloat_with_epsilon (back->points[i].x, l->points[i].x, 1e-12);
      g_assert_cmpfloat_with_epsilon (back->points[i].y, l->points[i].y, 1e-12);
    }
}

/* The five test pairs: each smile gains, each pair given swapped loses. */
static void
test_expression_gain (void)
{
  static const char *const ids[] = { "002", "030", "092", "119", "136" };

  for (guint i = 0; i < G_N_ELEMENTS (ids); i++)
    {
      g_autofree char *np = test_face_path ("neutral", ids[i], ".pts");
      g_autofree char *sp = test_face_path ("smiling", ids[i], ".pts");
      g_autoptr (CreaseLandmarks) neutral = crease_landmarks_load (np, NULL);
      g_autoptr (CreaseLandmarks) smile = crease_landmarks_load (sp, NULL);

      g_assert_nonnull (neutral);
      g_assert_nonnull (smile);
      g_assert_cmpfloat (crease_landmarks_expression_gain (neutral, smile), >, 0.03);
      g_assert_cmpfloat (crease_landmarks_expression_gain (smile, neutral), <, -0.03);
      g_assert_cmpfloat (fabs (crease_landmarks_expression_gain (neutral, neutral)), <, 1e-12);
    }
}

static void
test_pts_real (void)
{
  g_autofree char *path = test_face_path ("neutral", "002", ".pts");
  g_autoptr (CreaseLandmarks) l = NULL;
  g_autoptr (GError) error = NULL;
  g_autofree char *text = NULL;
  double x0, y0, x67, y67;
  char *end;

  g_assert_true (g_file_get_contents (path, &text, NULL, NULL));
  l = crease_landmarks_load (path, &error);
  g_assert_no_error (error);
  g_assert_cmpint (l->n, ==, 68);
  /* The first and last point lines, read independently. */
  x0 = g_ascii_strtod (strstr (text, "{\n") + 2, &end);
  y0 = g_ascii_strtod (end, NULL);
  end = g_strrstr (text, "\n}") - 1;
  while (*end != '\n')
    end--;
  x67 = g_ascii_strtod (end + 1, &end);
  y67 = g_ascii_strtod (end, NULL);
  g_assert_cmpfloat (l->points[0].x, ==, x0 - 1);
  g_assert_cmpfloat (l->points[0].y, ==, y0 - 1);
  g_assert_cmpfloat (l->points[67].x, ==, x67 - 1);
  g_assert_cmpfloat (l->points[67].y, ==, y67 - 1);
  g_assert_true (crease_landmarks_check (l, 1350, 1350, "source neutral", &error));
  g_assert_no_error (error);
}

/* A .pts text announcing @n_points and holding @n_lines_of_points point lines, then
 * edited: @edits is a NULL-terminated list of pairs (1-based line number, new text),
 * where the text DELETE removes the line. */
#define DELETE "\x7f"

static char *
pts_text (int n_points, int n_lines_of_points, const char *const *edits)
{
  GString *s = g_string_new (NULL);

  g_string_append_printf (s, "version: 1\nn_points: %d\n{\n", n_points);
  for (int i = 0; i < n_lines_of_points; i++)
    g_string_append_printf (s, "%d.5 %d\n", 300 + i, 400 + 2 * i);
  g_string_append (s, "}\n");
  if (edits == NULL)
    return g_string_free (s, FALSE);
  {
    g_auto (GStrv) lines = g_strsplit (s->str, "\n", -1);
    GString *out = g_string_new (NULL);

    for (int i = 0; lines[i] != NULL; i++)
      {
        const char *text = lines[i];

        for (int k = 0; edits[k] != NULL; k += 2)
          if (atoi (edits[k]) == i + 1)
            text = edits[k + 1];
        if (strcmp (text, DELETE) != 0)
          {
            g_string_append (out, text);
            if (lines[i + 1] != NULL)
              g_string_append_c (out, '\n');
          }
      }
    g_string_free (s, TRUE);
    return g_string_free (out, FALSE);
  }
}

static void
assert_pts_error (const char *text, int line, const char *fragment)
{
  g_autofree char *path = tmp_path ("bad.pts");
  g_autofree char *want = g_strdup_printf ("line %d:", line);
  g_autoptr (GError) error = NULL;

  g_file_set_contents (path, text, -1, &error);
  g_assert_no_error (error);
  g_assert_null (crease_landmarks_load (path, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  if (strstr (error->message, "bad.pts") == NULL || strstr (error->message, want) == NULL ||
      (fragment != NULL && strstr (error->message, fragment) == NULL))
    g_error ("message “%s” lacks the file, “%s” or “%s”", error->message, want,
             fragment ? fragment : "");
}

static void
test_pts_errors (void)
{
  /* Lines: 1 version, 2 n_points, 3 "{", 4..71 the 68 points, 72 "}". */
  {
    g_autofree char *t = pts_text (67, 67, NULL);

    assert_pts_error (t, 2, "67");
  }
  {
    g_autofree char *t = pts_text (68, 67, NULL);   /* "}" on line 71 */

    assert_pts_error (t, 71, "only 67");
  }
  {
    g_autofree char *t = pts_text (68, 69, NULL);   /* an extra point on line 72 */

    assert_pts_error (t, 72, "more points");
  }
  {
    const char *e[] = { "9", "300 abc", NULL };
    g_autofree char *t = pts_text (68, 68, e);

    assert_pts_error (t, 9, "landmark 5");
  }
  {
    const char *e[] = { "14", "nan 12", NULL };
    g_autofree char *t = pts_text (68, 68, e);

    assert_pts_error (t, 14, "finite");
  }
  {
    const char *e[] = { "20", "12 -inf", NULL };
    g_autofree char *t = pts_text (68, 68, e);

    assert_pts_error (t, 20, "finite");
  }
  {
    const char *e[] = { "5", "1 2 3", NULL };
    g_autofree char *t = pts_text (68, 68, e);

    assert_pts_error (t, 5, "landmark 1");
  }
  {
    const char *e[] = { "6", "0x10 5", NULL };
    g_autofree char *t = pts_text (68, 68, e);

    assert_pts_error (t, 6, NULL);
  }
  {
    const char *e[] = { "7", "", NULL };
    g_autofree char *t = pts_text (68, 68, e);

    assert_pts_error (t, 7, NULL);
  }
  {
    const char *e[] = { "3", DELETE, NULL };        /* no "{" */
    g_autofree char *t = pts_text (68, 68, e);

    assert_pts_error (t, 3, "{");
  }
  {
    const char *e[] = { "72", DELETE, NULL };       /* no "}": the file ends */
    g_autofree char *t = pts_text (68, 68, e);

    assert_pts_error (t, 72, "}");
  }
  {
    const char *e[] = { "1", DELETE, NULL };        /* no version */
    g_autofree char *t = pts_text (68, 68, e);

    assert_pts_error (t, 1, "version");
  }
  {
    const char *e[] = { "1", "version: 2", NULL };
    g_autofree char *t = pts_text (68, 68, e);

    assert_pts_error (t, 1, "version");
  }
  {
    const char *e[] = { "2", "n_points 68", NULL };
    g_autofree char *t = pts_text (68, 68, e);

    assert_pts_error (t, 2, "n_points");
  }
  {
    const char *e[] = { "73", "junk", NULL };
    g_autofree char *t = pts_text (68, 68, e);

    assert_pts_error (t, 73, "junk");
  }
  assert_pts_error ("", 1, "version");
}

/* Random damage to a good file: an error with a line number, or a successful load;
 * never a crash (a small fuzz, with a fixed seed). */
static void
test_pts_damaged (void)
{
  g_autofree char *good = pts_text (CREASE_N_IBUG, CREASE_N_IBUG, NULL);
  g_autofree char *path = tmp_path ("damaged.pts");
  static const char junk[] = "0123456789 .-+eE{}:\n\r\tnaifx\x7f\xc3";
  GRand *rand = g_rand_new_with_seed (68);
  gsize len = strlen (good);

  for (int k = 0; k < 300; k++)
    {
      g_autofree char *text = g_strdup (good);
      g_autoptr (CreaseLandmarks) l = NULL;
      g_autoptr (GError) error = NULL;
      int n = g_rand_int_range (rand, 1, 4);

      for (int j = 0; j < n; j++)
        {
          int at = g_rand_int_range (rand, 0, len);

          text[at] = junk[g_rand_int_range (rand, 0, sizeof junk - 1)];
        }
      g_file_set_contents (path, text, g_rand_boolean (rand) ? (gssize) len
                                       : g_rand_int_range (rand, 0, len), NULL);
      l = crease_landmarks_load (path, &error);
      if (l == NULL)
        {
          g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
          g_assert_nonnull (strstr (error->message, "damaged.pts"));
        }
      else
        for (int i = 0; i < l->n; i++)
          g_assert_true (isfinite (l->points[i].x) && isfinite (l->points[i].y));
    }
  g_rand_free (rand);
}

static void
test_pts_tolerated (void)
{
  g_autofree char *path = tmp_path ("ok.pts");
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseLandmarks) l = NULL;
  g_autoptr (CreaseLandmarks) crlf = NULL;
  g_autofree char *t = pts_text (CREASE_N_FULL, CREASE_N_FULL, NULL);
  g_autoptr (GString) dos = g_string_new (NULL);

  g_file_set_contents (path, t, -1, &error);
  l = crease_landmarks_load (path, &error);
  g_assert_no_error (error);
  g_assert_cmpint (l->n, ==, 79);
  g_assert_cmpfloat (l->points[78].x, ==, 300 + 78 + 0.5 - 1);
  g_assert_cmpfloat (l->points[78].y, ==, 400 + 2 * 78 - 1);

  /* CRLF line ends, runs of blanks and tabs, blank lines after "}". */
  for (const char *c = t; *c; c++)
    if (*c == '\n')
      g_string_append (dos, "\r\n");
    else if (*c == ' ')
      g_string_append (dos, " \t ");
    else
      g_string_append_c (dos, *c);
  g_string_append (dos, "\r\n\r\n");
  g_file_set_contents (path, dos->str, dos->len, &error);
  crlf = crease_landmarks_load (path, &error);
  g_assert_no_error (error);
  g_assert_true (crease_landmarks_equal (l, crlf));

  /* A UTF-8 byte-order mark before "version: 1". */
  {
    g_autofree char *bom = g_strconcat ("\xef\xbb\xbf", t, NULL);
    g_autoptr (CreaseLandmarks) marked = crease_landmarks_parse (bom, strlen (bom), "bom.pts",
                                                                 &error);

    g_assert_no_error (error);
    g_assert_true (crease_landmarks_equal (l, marked));
  }
}

static void
test_pts_io_errors (void)
{
  g_autofree char *missing = tmp_path ("missing.pts");
  g_autofree char *binary = tmp_path ("binary.pts");
  g_autofree char *nodir = tmp_path ("no-dir/out.pts");
  g_autoptr (CreaseLandmarks) l = known_points (CREASE_N_IBUG);
  g_autoptr (GError) error = NULL;

  g_assert_null (crease_landmarks_load (missing, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_IO);
  g_assert_nonnull (strstr (error->message, "missing.pts"));
  g_clear_error (&error);

  g_file_set_contents (binary, "version: 1\n\0\1\2", 14, NULL);
  g_assert_null (crease_landmarks_load (binary, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_clear_error (&error);

  g_assert_false (crease_landmarks_save (l, nodir, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_IO);
  g_assert_nonnull (strstr (error->message, "out.pts"));
}

static void
test_check (void)
{
  g_autoptr (CreaseLandmarks) l = crease_landmarks_new (CREASE_N_IBUG);
  g_autoptr (GError) error = NULL;

  for (int i = 0; i < l->n; i++)
    l->points[i] = (CreasePoint) { i % 2 ? 99.0 : 0.0, i % 3 ? 49.0 : 0.0 };
  g_assert_true (crease_landmarks_check (l, 100, 50, "target neutral", &error));
  g_assert_no_error (error);

  l->points[40].x = 99.0000001;
  g_assert_false (crease_landmarks_check (l, 100, 50, "target neutral", &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_assert_nonnull (strstr (error->message, "40"));
  g_assert_nonnull (strstr (error->message, "target neutral"));
  g_clear_error (&error);

  l->points[40].x = 5;
  l->points[12].y = -0.001;
  g_assert_false (crease_landmarks_check (l, 100, 50, "source expression", &error));
  g_assert_nonnull (strstr (error->message, "12"));
  g_assert_nonnull (strstr (error->message, "source expression"));
  g_clear_error (&error);

  l->points[12].y = 3;
  l->points[60].x = NAN;
  g_assert_false (crease_landmarks_check (l, 100, 50, "source neutral", &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_assert_nonnull (strstr (error->message, "60"));
}

static void
test_parts (void)
{
  static const int sizes[CREASE_N_PARTS] = { 17, 5, 5, 9, 6, 6, 12, 8 };

  for (int n = CREASE_N_IBUG; n <= CREASE_N_FULL; n += CREASE_N_FOREHEAD)
    {
      int seen[CREASE_N_FULL] = { 0 };
      int total = 0;

      for (int p = 0; p < CREASE_N_PARTS; p++)
        {
          int idx[CREASE_N_FULL];
          int k = crease_part_indices (p, n, idx);

          g_assert_cmpint (k, ==, sizes[p] + (p == CREASE_PART_PROFILE && n == 79 ? 11 : 0));
          for (int j = 0; j < k; j++)
            {
              g_assert_cmpint (idx[j], >=, 0);
              g_assert_cmpint (idx[j], <, n);
              g_assert_cmpint (crease_part_of (idx[j]), ==, p);
              seen[idx[j]]++;
            }
          total += k;
        }
      g_assert_cmpint (total, ==, n);
      for (int i = 0; i < n; i++)
        g_assert_cmpint (seen[i], ==, 1);
    }
  /* Spot checks against the doc/algorithm.md §1 table. */
  g_assert_cmpint (crease_part_of (16), ==, CREASE_PART_PROFILE);
  g_assert_cmpint (crease_part_of (17), ==, CREASE_PART_RIGHT_BROW);
  g_assert_cmpint (crease_part_of (22), ==, CREASE_PART_LEFT_BROW);
  g_assert_cmpint (crease_part_of (35), ==, CREASE_PART_NOSE);
  g_assert_cmpint (crease_part_of (36), ==, CREASE_PART_RIGHT_EYE);
  g_assert_cmpint (crease_part_of (47), ==, CREASE_PART_LEFT_EYE);
  g_assert_cmpint (crease_part_of (59), ==, CREASE_PART_MOUTH);
  g_assert_cmpint (crease_part_of (60), ==, CREASE_PART_LIP);
  g_assert_cmpint (crease_part_of (67), ==, CREASE_PART_LIP);
  g_assert_cmpint (crease_part_of (68), ==, CREASE_PART_PROFILE);
  g_assert_cmpint (crease_part_of (78), ==, CREASE_PART_PROFILE);
  g_assert_cmpstr (crease_part_name (CREASE_PART_RIGHT_BROW), ==, "right brow");
  for (int p = 0; p < CREASE_N_PARTS; p++)
    for (int q = p + 1; q < CREASE_N_PARTS; q++)
      g_assert_cmpstr (crease_part_name (p), !=, crease_part_name (q));
}

static void
test_mirror (void)
{
  static const int pairs[][2] = {
    { 0, 16 }, { 1, 15 }, { 7, 9 }, { 17, 26 }, { 21, 22 }, { 36, 45 }, { 37, 44 },
    { 38, 43 }, { 39, 42 }, { 40, 47 }, { 41, 46 }, { 31, 35 }, { 32, 34 }, { 48, 54 },
    { 49, 53 }, { 50, 52 }, { 55, 59 }, { 56, 58 }, { 60, 64 }, { 61, 63 }, { 65, 67 },
    { 68, 78 }, { 72, 74 },
  };
  static const int midline[] = { 8, 27, 28, 29, 30, 33, 51, 57, 62, 66, 73 };
  const CreasePoint *mean = crease_mean_shape ();

  for (guint k = 0; k < G_N_ELEMENTS (pairs); k++)
    {
      g_assert_cmpint (crease_landmark_mirror (pairs[k][0]), ==, pairs[k][1]);
      g_assert_cmpint (crease_landmark_mirror (pairs[k][1]), ==, pairs[k][0]);
    }
  for (guint k = 0; k < G_N_ELEMENTS (midline); k++)
    g_assert_cmpint (crease_landmark_mirror (midline[k]), ==, midline[k]);
  for (int i = 0; i < CREASE_N_FULL; i++)
    {
      int m = crease_landmark_mirror (i);
      CreasePart p = crease_part_of (i), q = crease_part_of (m);

      g_assert_cmpint (crease_landmark_mirror (m), ==, i);
      /* Left and right parts swap, the others stay. */
      if (p == CREASE_PART_RIGHT_BROW || p == CREASE_PART_RIGHT_EYE)
        g_assert_cmpint (q, ==, p + 1);
      else if (p == CREASE_PART_LEFT_BROW || p == CREASE_PART_LEFT_EYE)
        g_assert_cmpint (q, ==, p - 1);
      else
        g_assert_cmpint (q, ==, p);
      /* Geometry: on the (nearly symmetric) mean face, the partner is the reflection
       * in the vertical midline, to within a small fraction of the IOD. */
      if (i < CREASE_N_IBUG)
        {
          g_assert_cmpfloat_with_epsilon (mean[m].x, -mean[i].x, 0.06);
          g_assert_cmpfloat_with_epsilon (mean[m].y, mean[i].y, 0.06);
        }
    }
}

static CreasePoint
mean_centre (const CreaseLandmarks *l, int first, int last)
{
  int idx[CREASE_N_FULL];

  for (int i = first; i <= last; i++)
    idx[i - first] = i;
  return crease_landmarks_centroid (l, idx, last - first + 1);
}

static void
test_mean_shape (void)
{
  g_autoptr (CreaseLandmarks) l = crease_landmarks_new (CREASE_N_IBUG);
  CreasePoint er, el, mouth, nose;

  memcpy (l->points, crease_mean_shape (), sizeof (CreasePoint) * CREASE_N_IBUG);
  er = mean_centre (l, 36, 41);
  el = mean_centre (l, 42, 47);
  mouth = mean_centre (l, 48, 59);
  nose = l->points[30];
  g_assert_cmpfloat_with_epsilon (er.x, -0.5, 1e-6);
  g_assert_cmpfloat_with_epsilon (er.y, 0.0, 1e-6);
  g_assert_cmpfloat_with_epsilon (el.x, 0.5, 1e-6);
  g_assert_cmpfloat_with_epsilon (el.y, 0.0, 1e-6);
  g_assert_cmpfloat_with_epsilon (crease_landmarks_iod (l), 1.0, 1e-6);
  /* y down: nose tip and mouth below the eyes, chin lowest, brows above. */
  g_assert_cmpfloat (nose.y, >, 0.3);
  g_assert_cmpfloat (mouth.y, >, nose.y);
  g_assert_cmpfloat (l->points[8].y, >, mouth.y);
  g_assert_cmpfloat (l->points[19].y, <, 0.0);
  g_assert_cmpfloat (fabs (nose.x), <, 0.05);
}

static void
test_three_points (void)
{
  const CreasePoint *mean = crease_mean_shape ();
  g_autoptr (CreaseLandmarks) m = crease_landmarks_new (CREASE_N_IBUG);
  CreasePoint cr, cl, cm;

  memcpy (m->points, mean, sizeof (CreasePoint) * CREASE_N_IBUG);
  cr = mean_centre (m, 36, 41);
  cl = mean_centre (m, 42, 47);
  cm = mean_centre (m, 48, 59);

  /* Arbitrary clicks (not a similarity of the mean): the centres land on them. */
  {
    CreasePoint r = { 512.25, 610.5 }, l = { 801.75, 580.0 }, mo = { 690.0, 940.125 };
    g_autoptr (CreaseLandmarks) out = crease_landmarks_from_three_points (r, l, mo);
    CreasePoint er = mean_centre (out, 36, 41), el = mean_centre (out, 42, 47);
    CreasePoint em = mean_centre (out, 48, 59);

    g_assert_cmpint (out->n, ==, 68);
    g_assert_cmpfloat_with_epsilon (er.x, r.x, 1e-9);
    g_assert_cmpfloat_with_epsilon (er.y, r.y, 1e-9);
    g_assert_cmpfloat_with_epsilon (el.x, l.x, 1e-9);
    g_assert_cmpfloat_with_epsilon (el.y, l.y, 1e-9);
    g_assert_cmpfloat_with_epsilon (em.x, mo.x, 1e-9);
    g_assert_cmpfloat_with_epsilon (em.y, mo.y, 1e-9);
  }
  /* Clicks at a scaled, shifted copy of the mean's own centres give that copy of the
   * mean: p -> 300 p + (650, 500). */
  {
    CreasePoint r = { 300 * cr.x + 650, 300 * cr.y + 500 };
    CreasePoint l = { 300 * cl.x + 650, 300 * cl.y + 500 };
    CreasePoint mo = { 300 * cm.x + 650, 300 * cm.y + 500 };
    g_autoptr (CreaseLandmarks) out = crease_landmarks_from_three_points (r, l, mo);

    for (int i = 0; i < CREASE_N_IBUG; i++)
      {
        g_assert_cmpfloat_with_epsilon (out->points[i].x, 300 * mean[i].x + 650, 1e-9);
        g_assert_cmpfloat_with_epsilon (out->points[i].y, 300 * mean[i].y + 500, 1e-9);
      }
  }
}

static void
test_centroid_iod (void)
{
  g_autoptr (CreaseLandmarks) l = crease_landmarks_new (CREASE_N_IBUG);
  static const int idx[] = { 3, 5, 9 };
  CreasePoint c;

  l->points[3] = (CreasePoint) { 1, 2 };
  l->points[5] = (CreasePoint) { 4, -1 };
  l->points[9] = (CreasePoint) { 7, 5 };
  c = crease_landmarks_centroid (l, idx, 3);
  g_assert_cmpfloat_with_epsilon (c.x, 4.0, 1e-12);   /* (1 + 4 + 7) / 3 */
  g_assert_cmpfloat_with_epsilon (c.y, 2.0, 1e-12);   /* (2 - 1 + 5) / 3 */

  /* Right eye points sum to (60, 30) -> centre (10, 5); left to (144, 66) -> (24, 11):
   * IOD = |(14, 6)| = sqrt (232). */
  for (int i = 36; i < 42; i++)
    l->points[i] = (CreasePoint) { i % 2 ? 8 : 12, i < 39 ? 4 : 6 };
  for (int i = 42; i < 48; i++)
    l->points[i] = (CreasePoint) { 24 + (i - 44.5) * 2, 11 };
  g_assert_cmpfloat_with_epsilon (crease_landmarks_iod (l), sqrt (232.0), 1e-12);
}

static void
remove_tree (const char *dir)
{
  g_autoptr (GDir) d = g_dir_open (dir, 0, NULL);
  const char *name;

  while (d != NULL && (name = g_dir_read_name (d)) != NULL)
    {
      g_autofree char *path = g_build_filename (dir, name, NULL);

      g_unlink (path);
    }
  g_rmdir (dir);
}

/* The one rule for the file beside a photo, in the CLI and the editor alike. */
static void
test_path_beside (void)
{
  static const char *const cases[][3] = {
    { "a/136.jpg", ".pts", "a/136.pts" },
    { "a/136.jpg", ".labels.png", "a/136.labels.png" },
    { "/x/y.z/136.tar.jpeg", ".pts", "/x/y.z/136.tar.pts" },
    { "136", ".pts", "136.pts" },
    { "dir.d/136", ".pts", "dir.d/136.pts" },
    { "a/.face", ".pts", "a/.face.pts" },
    { "a/.face.png", ".pts", "a/.face.pts" },
    { "face.", ".pts", "face.pts" },
  };

  for (guint i = 0; i < G_N_ELEMENTS (cases); i++)
    {
      g_autofree char *got = crease_path_beside (cases[i][0], cases[i][1]);

      g_assert_cmpstr (got, ==, cases[i][2]);
    }
}

static void
count_pixel_all (int x, int y, gpointer data)
{
  (*(int *) data)++;
}

static void
count_pixel (int x, int y, gpointer data)
{
  int *count = data;

  g_assert_cmpint (x, >=, -2);
  g_assert_cmpint (y, <, 3);
  (*count)++;
}

/* Each side of the box from a different point, the first and the last among them; a
 * fifth point past n must not count. */
static void
test_points_bounds (void)
{
  const CreasePoint p[] = { { -3.5, 2 }, { 1, -7.25 }, { 6, 0 }, { 0.5, 9 }, { 100, -100 } };
  double x0, y0, x1, y1;

  crease_points_bounds (p, 4, &x0, &y0, &x1, &y1);
  g_assert_cmpfloat (x0, ==, -3.5);
  g_assert_cmpfloat (y0, ==, -7.25);
  g_assert_cmpfloat (x1, ==, 6);
  g_assert_cmpfloat (y1, ==, 9);
  crease_points_bounds (p + 1, 1, &x0, &y0, &x1, &y1);
  g_assert_cmpfloat (x0, ==, 1);
  g_assert_cmpfloat (x1, ==, 1);
  g_assert_cmpfloat (y0, ==, -7.25);
  g_assert_cmpfloat (y1, ==, -7.25);
  crease_points_bounds (p, 0, &x0, &y0, &x1, &y1);
  g_assert_true (isinf (x0) && x0 > 0 && isinf (y0) && y0 > 0);
  g_assert_true (isinf (x1) && x1 < 0 && isinf (y1) && y1 < 0);
}

/* A 10 x 10 square from (-5, -5) with a 4 x 4 hole: whole pixels inside the square and
 * outside the hole, clipped to x >= -2 and y < 3. */
static void
test_polygon_foreach (void)
{
  const CreasePoint square[] = { { -5.5, -5.5 }, { 4.5, -5.5 }, { 4.5, 4.5 }, { -5.5, 4.5 } };
  const CreasePoint hole[] = { { -2.5, -2.5 }, { 1.5, -2.5 }, { 1.5, 1.5 }, { -2.5, 1.5 } };
  int all = 0, holed = 0, clipped = 0;

  crease_polygon_foreach (square, 4, NULL, 0, -100, -100, 100, 100, count_pixel_all, &all);
  g_assert_cmpint (all, ==, 100);
  crease_polygon_foreach (square, 4, hole, 4, -100, -100, 100, 100, count_pixel_all, &holed);
  g_assert_cmpint (holed, ==, 100 - 16);
  crease_polygon_foreach (square, 4, hole, 4, -2, -100, 100, 3, count_pixel, &clipped);
  /* x from -2 to 4 and y from -5 to 2: 7 x 8, less the hole's 4 x 4. */
  g_assert_cmpint (clipped, ==, 56 - 16);
}

int
main (int argc, char **argv)
{
  g_autoptr (GError) error = NULL;
  int status;

  g_test_init (&argc, &argv, NULL);
  tmp_dir = g_dir_make_tmp ("crease-test-landmarks-XXXXXX", &error);
  g_assert_no_error (error);

  g_test_add_func ("/landmarks/new-copy-equal", test_new_copy_equal);
  g_test_add_func ("/landmarks/pts-round-trip", test_pts_round_trip);
  g_test_add_func ("/landmarks/pts-round-trip-full", test_pts_round_trip_full);
  g_test_add_func ("/landmarks/pts-real", test_pts_real);
  g_test_add_func ("/landmarks/expression-gain", test_expression_gain);
  g_test_add_func ("/landmarks/pts-errors", test_pts_errors);
  g_test_add_func ("/landmarks/pts-damaged", test_pts_damaged);
  g_test_add_func ("/landmarks/pts-tolerated", test_pts_tolerated);
  g_test_add_func ("/landmarks/pts-io-errors", test_pts_io_errors);
  g_test_add_func ("/landmarks/check", test_check);
  g_test_add_func ("/landmarks/parts", test_parts);
  g_test_add_func ("/landmarks/mirror", test_mirror);
  g_test_add_func ("/landmarks/mean-shape", test_mean_shape);
  g_test_add_func ("/landmarks/three-points", test_three_points);
  g_test_add_func ("/landmarks/centroid-iod", test_centroid_iod);
  g_test_add_func ("/landmarks/path-beside", test_path_beside);
  g_test_add_func ("/landmarks/points-bounds", test_points_bounds);
  g_test_add_func ("/landmarks/polygon-foreach", test_polygon_foreach);
  status = g_test_run ();
  remove_tree (tmp_dir);
  g_free (tmp_dir);
  return status;
}
