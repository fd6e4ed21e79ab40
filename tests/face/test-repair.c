/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Landmark repairs and refusals (doc/algorithm.md §1), the fold repair of the result
 * (§3) and the reports of both (§9): one synthetic case per repair class, and whole runs. */
#include "config.h"

#include <gdk-pixbuf/gdk-pixbuf.h>
#include <json-glib/json-glib.h>
#include <math.h>
#include <string.h>

#include "crease-demo.h"
#include "crease-error.h"
#include "crease-mesh.h"
#include "crease-pipeline.h"
#include "crease-repair.h"
#include "crease-report.h"
#include "crease-transfer.h"
#include "repair-util.h"
#include "test-util.h"

/* The signed opening of pair (upper, lower) across the axis left -> right. */
static double
opening (const CreaseLandmarks *l, int left, int right, int upper, int lower)
{
  const CreasePoint *p = l->points;
  double ax = p[right].x - p[left].x, ay = p[right].y - p[left].y, len = hypot (ax, ay);

  return ((p[lower].x - p[upper].x) * -ay + (p[lower].y - p[upper].y) * ax) / len;
}

static const CreaseRepair *
find_repair (const GArray *repairs, CreaseRepairImage image, CreasePart part)
{
  for (guint i = 0; i < repairs->len; i++)
    {
      const CreaseRepair *r = &g_array_index (repairs, CreaseRepair, i);
      if (r->image == image && r->part == part)
        return r;
    }
  return NULL;
}

static gboolean
repair_has (const CreaseRepair *r, int landmark)
{
  for (int k = 0; k < r->n_landmarks; k++)
    if (r->landmarks[k] == landmark)
      return TRUE;
  return FALSE;
}

/* ---- §1 repairs ---- */

/* dlib's closed mouth: the lower inner lip 2.5 px above the upper one. The pairs go to
 * their midline, 0.01 IOD apart, moving only across the mouth's axis. */
static void
test_crossed_lips (void)
{
  CreaseInputs in;
  CreaseLandmarks *tn;
  g_autoptr (CreaseLandmarks) fixed = NULL;
  g_autoptr (GArray) repairs = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));
  const CreaseRepair *r;
  double iod, mid_y[3];
  const int upper[3] = { 61, 62, 63 }, lower[3] = { 67, 66, 65 };
  int w, h;

  demo_inputs (&in);
  tn = in.landmarks[CREASE_ROLE_TN];
  w = in.image[CREASE_ROLE_TN]->width;
  h = in.image[CREASE_ROLE_TN]->height;
  iod = crease_landmarks_iod (tn);
  for (int k = 0; k < 3; k++)
    {
      double y = (tn->points[upper[k]].y + tn->points[lower[k]].y) / 2;
      tn->points[upper[k]].y = y + 1.25;
      tn->points[lower[k]].y = y - 1.25;
      tn->points[lower[k]].x = tn->points[upper[k]].x;
      mid_y[k] = y;
    }
  fixed = repaired (tn, w, h, CREASE_REPAIR_TARGET_NEUTRAL, repairs);
  for (int k = 0; k < 3; k++)
    {
      g_assert_cmpfloat_with_epsilon (opening (fixed, 60, 64, upper[k], lower[k]), 0.01 * iod,
                                      1e-9);
      g_assert_cmpfloat_with_epsilon ((fixed->points[upper[k]].y + fixed->points[lower[k]].y) / 2,
                                      mid_y[k], 0.05);
    }
  g_assert_cmpuint (repairs->len, ==, 1);
  r = find_repair (repairs, CREASE_REPAIR_TARGET_NEUTRAL, CREASE_PART_LIP);
  g_assert_nonnull (r);
  g_assert_cmpint (r->n_landmarks, ==, 6);
  for (int k = 0; k < 3; k++)
    g_assert_true (repair_has (r, upper[k]) && repair_has (r, lower[k]));
  g_assert_cmpfloat_with_epsilon (r->moved_px, moved_most (tn, fixed), 1e-12);
  g_assert_cmpfloat (r->moved_px, >, 1.25);
  g_assert_cmpfloat (r->moved_px, <, 1.25 + 0.01 * iod);
  g_assert_cmpfloat_with_epsilon (r->moved_iod, r->moved_px / iod, 1e-12);
  /* Nothing else moved. */
  for (int i = 0; i < tn->n; i++)
    if (crease_part_of (i) != CREASE_PART_LIP)
      g_assert_true (tn->points[i].x == fixed->points[i].x && tn->points[i].y == fixed->points[i].y);
  crease_inputs_clear (&in);
}

/* A closed mouth under a moustache, as a detector may see it: 092's lower inner lip found
 * up in the upper lip, 0.10-0.16 IOD above the upper inner lip. A midline would leave
 * the pairs 0.05-0.08 IOD above the line between the lips, the corners where they are: a
 * W. Drawn again from the outer lip, each pair is within 0.025 IOD of the line the set's
 * own landmarks give, 0.01 IOD apart. */
static void
test_lost_lip (void)
{
  g_autoptr (CreaseLandmarks) truth = load_face ("neutral/092.pts");
  g_autoptr (CreaseLandmarks) lost = crease_landmarks_copy (truth);
  g_autoptr (CreaseLandmarks) fixed = NULL;
  g_autoptr (GArray) repairs = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));
  const double pulled[3] = { 0.10, 0.16, 0.10 };
  const int upper[3] = { 61, 62, 63 }, lower[3] = { 67, 66, 65 };
  double iod = crease_landmarks_iod (truth);

  for (int k = 0; k < 3; k++)
    lost->points[lower[k]].y -= pulled[k] * iod;
  fixed = repaired (lost, 1350, 1350, CREASE_REPAIR_SOURCE_NEUTRAL, repairs);
  for (int k = 0; k < 3; k++)
    {
      double mid = (truth->points[upper[k]].y + truth->points[lower[k]].y) / 2;
      double got = (fixed->points[upper[k]].y + fixed->points[lower[k]].y) / 2;

      g_test_message ("pair %d/%d: %.1f px from the landmarks' line", upper[k], lower[k],
                      got - mid);
      g_assert_cmpfloat (fabs (got - mid), <, 0.025 * iod);
      g_assert_cmpfloat_with_epsilon (opening (fixed, 60, 64, upper[k], lower[k]), 0.01 * iod,
                                      1e-6);
    }
  g_assert_true (fixed->points[60].x == truth->points[60].x
                 && fixed->points[64].y == truth->points[64].y);
  g_assert_nonnull (find_repair (repairs, CREASE_REPAIR_SOURCE_NEUTRAL, CREASE_PART_LIP));
}

/* A closed eye with its lids on top of each other, and a mouth corner on the inner
 * lip's: the lids are opened to 0.01 IOD, the corner moved along its contour. */
static void
test_coincident_lids_and_points (void)
{
  CreaseInputs in;
  CreaseLandmarks *sn;
  g_autoptr (CreaseLandmarks) fixed = NULL;
  g_autoptr (GArray) repairs = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));
  g_autofree char *summary = NULL;
  const CreaseRepair *eye, *lip;
  double iod;
  int w, h;

  demo_inputs (&in);
  sn = in.landmarks[CREASE_ROLE_SN];
  w = in.image[CREASE_ROLE_SN]->width;
  h = in.image[CREASE_ROLE_SN]->height;
  sn->points[41] = sn->points[37];
  sn->points[40] = sn->points[38];
  sn->points[60] = sn->points[48];
  iod = crease_landmarks_iod (sn);
  fixed = repaired (sn, w, h, CREASE_REPAIR_SOURCE_NEUTRAL, repairs);
  g_assert_cmpfloat_with_epsilon (opening (fixed, 36, 39, 37, 41), 0.01 * iod, 1e-9);
  g_assert_cmpfloat_with_epsilon (opening (fixed, 36, 39, 38, 40), 0.01 * iod, 1e-9);
  eye = find_repair (repairs, CREASE_REPAIR_SOURCE_NEUTRAL, CREASE_PART_RIGHT_EYE);
  g_assert_nonnull (eye);
  g_assert_cmpint (eye->n_landmarks, ==, 4);
  g_assert_cmpfloat_with_epsilon (eye->moved_px, 0.005 * iod, 1e-9);
  /* The inner-lip corner leaves the outer one along the inner lip, by 0.01 IOD. */
  lip = find_repair (repairs, CREASE_REPAIR_SOURCE_NEUTRAL, CREASE_PART_LIP);
  g_assert_nonnull (lip);
  g_assert_cmpint (lip->n_landmarks, ==, 1);
  g_assert_cmpint (lip->landmarks[0], ==, 60);
  g_assert_cmpfloat_with_epsilon (lip->moved_px, 0.01 * iod, 1e-9);
  g_assert_true (fixed->points[48].x == sn->points[48].x && fixed->points[48].y == sn->points[48].y);
  g_assert_cmpuint (repairs->len, ==, 2);
  summary = crease_repairs_summary (repairs);
  g_test_message ("%s", summary);
  g_assert_true (g_str_has_prefix (summary, "repaired: source-neutral right eye 37,38,40,41 ("));
  g_assert_nonnull (strstr (summary, "; source-neutral inner lip 60 ("));
  crease_inputs_clear (&in);
}

static void
expect_refused (const CreaseLandmarks *l, int w, int h, const char *const *needles)
{
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseLandmarks) copy = crease_landmarks_copy (l);
  g_autoptr (GArray) repairs = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));

  g_assert_false (crease_landmarks_repair (copy, w, h, CREASE_REPAIR_SOURCE_EXPRESSION,
                                           repairs, &error));
  g_assert_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS);
  g_test_message ("%s", error->message);
  g_assert_nonnull (strstr (error->message, "source expression"));
  for (int k = 0; needles[k]; k++)
    g_assert_nonnull (strstr (error->message, needles[k]));
  g_assert_cmpmem (copy->points, sizeof (CreasePoint) * copy->n, l->points,
                   sizeof (CreasePoint) * l->n);
  g_assert_cmpuint (repairs->len, ==, 0);
}

/* The refusals of §1, each naming the image and the landmarks. */
static void
test_refusals (void)
{
  CreaseInputs in;
  CreaseLandmarks *se, *bad;
  CreasePoint c;
  int w, h;

  demo_inputs (&in);
  se = in.landmarks[CREASE_ROLE_SE];
  w = in.image[CREASE_ROLE_SE]->width;
  h = in.image[CREASE_ROLE_SE]->height;

  bad = crease_landmarks_copy (se);
  bad->points[33].y = NAN;
  expect_refused (bad, w, h, (const char *[]) { "Landmark 33", "not a finite", NULL });
  crease_landmarks_free (bad);

  bad = crease_landmarks_copy (se);
  bad->points[8].y = h + 3;
  expect_refused (bad, w, h, (const char *[]) { "Landmark 8", "outside", NULL });
  crease_landmarks_free (bad);

  /* IOD 9.5 px: shrunk about the nose tip. */
  bad = crease_landmarks_copy (se);
  c = se->points[30];
  {
    double k = 9.5 / crease_landmarks_iod (se);
    for (int i = 0; i < bad->n; i++)
      {
        bad->points[i].x = c.x + (se->points[i].x - c.x) * k;
        bad->points[i].y = c.y + (se->points[i].y - c.y) * k;
      }
  }
  expect_refused (bad, w, h, (const char *[]) { "9.5 px", "36-41", "42-47", NULL });
  /* ... and at 10.5 px it is a face. */
  {
    double k = 10.5 / 9.5;
    g_autoptr (GError) error = NULL;
    for (int i = 0; i < bad->n; i++)
      {
        bad->points[i].x = c.x + (bad->points[i].x - c.x) * k;
        bad->points[i].y = c.y + (bad->points[i].y - c.y) * k;
      }
    g_assert_true (crease_landmarks_refuse (bad, w, h, CREASE_REPAIR_SOURCE_EXPRESSION, &error));
  }
  crease_landmarks_free (bad);

  /* Mirrored: x -> w - 1 - x, the indices unchanged. */
  bad = crease_landmarks_copy (se);
  for (int i = 0; i < bad->n; i++)
    bad->points[i].x = w - 1 - se->points[i].x;
  expect_refused (bad, w, h, (const char *[]) { "mirrored", "36-41", "42-47", NULL });
  crease_landmarks_free (bad);

  /* One part inside out: the mouth's corners swapped. */
  bad = crease_landmarks_copy (se);
  bad->points[48] = se->points[54];
  bad->points[54] = se->points[48];
  expect_refused (bad, w, h, (const char *[]) { "mouth", "inside out", "48", "54", NULL });
  crease_landmarks_free (bad);

  /* A head upside down (rotated, not mirrored) is a face. */
  {
    g_autoptr (GError) error = NULL;
    bad = crease_landmarks_copy (se);
    for (int i = 0; i < bad->n; i++)
      {
        bad->points[i].x = w - 1 - se->points[i].x;
        bad->points[i].y = h - 1 - se->points[i].y;
      }
    g_assert_true (crease_landmarks_refuse (bad, w, h, CREASE_REPAIR_SOURCE_EXPRESSION, &error));
    g_assert_no_error (error);
    crease_landmarks_free (bad);
  }
  crease_inputs_clear (&in);
}

/* ---- whole runs ---- */

/* The report's root object, parsed. */
static JsonObject *
report_object (const char *json, JsonParser *parser)
{
  g_autoptr (GError) error = NULL;

  g_assert_true (json_parser_load_from_data (parser, json, -1, &error));
  g_assert_no_error (error);
  return json_node_get_object (json_parser_get_root (parser));
}

/* The pipeline repairs every input before anything else and reports it (§9 keys). */
static void
test_run_reports_repairs (void)
{
  CreaseInputs in;
  g_autoptr (CreaseResult) r = NULL;
  g_autofree char *json = NULL, *text = NULL;
  CreaseLandmarks *tn;

  demo_inputs (&in);
  r = run_ok (&in);
  json = crease_report_to_json (r, CREASE_METHOD_WARP);
  {
    g_autoptr (JsonParser) parser = json_parser_new ();
    JsonObject *root = report_object (json, parser);
    JsonObject *mesh = json_object_get_object_member (root, "mesh");

    g_assert_cmpuint (json_array_get_length (json_object_get_array_member (root, "repairs")), ==, 0);
    g_assert_cmpint (json_object_get_int_member (mesh, "inverted"), ==, 0);
    g_assert_cmpfloat (json_object_get_double_member (mesh, "min_angle_deg"), ==,
                       r->mesh_min_angle_deg);
  }
  text = crease_report_to_text (r, CREASE_METHOD_WARP);
  g_assert_nonnull (strstr (text, "no repairs\n"));
  g_clear_pointer (&json, g_free);
  g_clear_pointer (&text, g_free);
  g_clear_pointer (&r, crease_result_free);

  tn = in.landmarks[CREASE_ROLE_TN];
  tn->points[66] = tn->points[62];
  tn->points[66].y -= 2;
  r = run_ok (&in);
  log_repairs (r);
  g_assert_nonnull (find_repair (r->repairs, CREASE_REPAIR_TARGET_NEUTRAL, CREASE_PART_LIP));
  g_assert_nonnull (r->landmarks_used[CREASE_ROLE_TN]);
  g_assert_cmpfloat (opening (r->landmarks_used[CREASE_ROLE_TN], 60, 64, 62, 66), >, 0);
  json = crease_report_to_json (r, CREASE_METHOD_WARP);
  {
    g_autoptr (JsonParser) parser = json_parser_new ();
    JsonObject *root = report_object (json, parser);
    JsonArray *list = json_object_get_array_member (root, "repairs");
    JsonObject *first;
    JsonArray *moved;
    const CreaseRepair *want = &g_array_index (r->repairs, CreaseRepair, 0);

    g_assert_cmpuint (json_array_get_length (list), ==, r->repairs->len);
    first = json_array_get_object_element (list, 0);
    g_assert_cmpstr (json_object_get_string_member (first, "image"), ==, "target-neutral");
    g_assert_cmpstr (json_object_get_string_member (first, "part"), ==, "inner lip");
    moved = json_object_get_array_member (first, "landmarks");
    g_assert_cmpuint (json_array_get_length (moved), ==, want->n_landmarks);
    for (int k = 0; k < want->n_landmarks; k++)
      g_assert_cmpint (json_array_get_int_element (moved, k), ==, want->landmarks[k]);
    g_assert_cmpfloat (json_object_get_double_member (first, "moved_px"), ==, want->moved_px);
    g_assert_cmpfloat (json_object_get_double_member (first, "moved_iod"), ==, want->moved_iod);
  }
  text = crease_report_to_text (r, CREASE_METHOD_WARP);
  g_assert_nonnull (strstr (text, "repaired: target-neutral inner lip 62,66 ("));
  crease_inputs_clear (&in);
}

/* An open source mouth onto a closed target (dlib's crossed inner lip): the target's
 * lip is repaired, the result is unfolded, and the mouth opens in it (§2.5 looks at
 * both neutrals, so the closed target does not flatten it). */
static void
test_open_onto_closed (void)
{
  CreaseInputs in;
  g_autoptr (CreaseResult) r = NULL;
  CreaseLandmarks *tn, *se;
  double iod_tn, open_se;

  demo_inputs (&in);
  tn = in.landmarks[CREASE_ROLE_TN];
  se = in.landmarks[CREASE_ROLE_SE];
  iod_tn = crease_landmarks_iod (tn);
  /* Close the target's mouth, crossed by 2 px. */
  for (int k = 0; k < 3; k++)
    {
      int u = 61 + k, l = 67 - k;
      double y = (tn->points[u].y + tn->points[l].y) / 2;
      tn->points[u].y = y + 1;
      tn->points[l].y = y - 1;
    }
  /* Open the source expression's. */
  for (int k = 0; k < 3; k++)
    {
      se->points[61 + k].y -= 0.02 * crease_landmarks_iod (se);
      se->points[67 - k].y += 0.05 * crease_landmarks_iod (se);
    }
  open_se = opening (se, 60, 64, 62, 66) / crease_landmarks_iod (se);
  r = run_ok (&in);
  log_repairs (r);
  g_assert_nonnull (find_repair (r->repairs, CREASE_REPAIR_TARGET_NEUTRAL, CREASE_PART_LIP));
  g_assert_cmpfloat (opening (r->landmarks_te, 60, 64, 62, 66) / iod_tn, >, 0.5 * open_se);
  crease_inputs_clear (&in);
}

/* A smile whose transfer crosses the inner lip's corners over the outer lip's: the
 * source smiles with its inner corners just inside the outer ones, and the target's
 * inner lip is wider for its mouth than the source's, so that eq. 1 (a ratio per part)
 * puts them outside. Every input is a valid face; the result's landmarks are moved by
 * the least change that unfolds it, reported as a repair of the result under 0.15 IOD. */
static void
test_smile_that_folds (void)
{
  CreaseInputs in;
  g_autoptr (CreaseResult) r = NULL;
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseLandmarks) te = NULL;
  CreaseLandmarks *se, *sn;
  double iod;
  const CreaseRepair *fix = NULL;

  demo_inputs (&in);
  se = in.landmarks[CREASE_ROLE_SE];
  sn = in.landmarks[CREASE_ROLE_SN];
  iod = crease_landmarks_iod (in.landmarks[CREASE_ROLE_TN]);
  for (int k = 0; k < 2; k++)
    {
      int inner = k ? 64 : 60, outer = k ? 54 : 48;
      double inward = k ? -1 : 1;

      se->points[inner].x = se->points[outer].x + inward * 0.02 * iod;
      se->points[inner].y = se->points[outer].y;
      sn->points[inner].x += inward * 0.08 * crease_landmarks_iod (sn);
    }
  /* The plain transfer folds the result. */
  {
    g_autoptr (CreaseTopology) topo = NULL;
    g_autoptr (CreaseMesh) mesh = NULL;
    int w = in.image[CREASE_ROLE_TN]->width, h = in.image[CREASE_ROLE_TN]->height;

    te = crease_transfer (sn, se, in.landmarks[CREASE_ROLE_TN], NULL, &error);
    g_assert_no_error (error);
    topo = crease_topology_build (in.landmarks[CREASE_ROLE_TN], w, h, &error);
    g_assert_no_error (error);
    mesh = crease_mesh_place (topo, te, CREASE_MESH_TARGET_GRID, "result", &error);
    g_assert_error (error, CREASE_ERROR, CREASE_ERROR_FOLD);
    g_test_message ("unrepaired: %s", error->message);
    g_assert_null (mesh);
  }
  r = run_ok (&in);
  log_repairs (r);
  for (guint i = 0; i < r->repairs->len; i++)
    {
      const CreaseRepair *ri = &g_array_index (r->repairs, CreaseRepair, i);

      if (ri->image == CREASE_REPAIR_RESULT && (fix == NULL || ri->moved_px > fix->moved_px))
        fix = ri;
    }
  g_assert_nonnull (fix);
  g_assert_cmpfloat (fix->moved_px, >, 0);
  g_assert_cmpfloat (fix->moved_iod, <=, 0.15);
  g_assert_cmpfloat_with_epsilon (fix->moved_iod, fix->moved_px / iod, 1e-9);
  /* Only the result's landmarks of the repair moved, and by at most its figure. */
  {
    double most = 0;
    for (int i = 0; i < te->n; i++)
      {
        double d = hypot (r->landmarks_te->points[i].x - te->points[i].x,
                          r->landmarks_te->points[i].y - te->points[i].y);
        gboolean listed = FALSE;

        for (guint k = 0; k < r->repairs->len; k++)
          {
            const CreaseRepair *rk = &g_array_index (r->repairs, CreaseRepair, k);
            listed |= rk->image == CREASE_REPAIR_RESULT && repair_has (rk, i);
          }
        if (!listed)
          g_assert_cmpfloat (d, ==, 0);
        most = MAX (most, d);
      }
    g_assert_cmpfloat (most, <=, 0.15 * iod + 1e-9);
  }
  crease_inputs_clear (&in);
}

/* A transferred set's closed contours are held apart as the inputs' are, about each pair's
 * midpoint and across its axis: a result equal to the target stays as it is, a pair the
 * motion crossed or brought nearer than the closed gap goes to that gap, one already
 * further apart stays, and a target's own narrower pair is the limit. */
static void
test_hold_closed (void)
{
  g_autoptr (CreaseLandmarks) tn = load_face ("neutral/002.pts");
  g_autoptr (CreaseLandmarks) te = NULL;
  double gap, mid;

  g_assert_true (crease_landmarks_repair (tn, 1350, 1350, CREASE_REPAIR_TARGET_NEUTRAL,
                                          NULL, NULL));
  gap = CREASE_CLOSED_GAP * crease_landmarks_iod (tn);
  te = crease_landmarks_copy (tn);
  crease_landmarks_hold_closed (te, tn);
  g_assert_true (crease_landmarks_equal (te, tn));

  /* The result's axis 60 -> 64 level, so that "across" is y; the target's 63/65 0.1 px
   * apart across its own axis. */
  {
    CreasePoint *t = tn->points;
    double ax = t[64].x - t[60].x, ay = t[64].y - t[60].y, len = hypot (ax, ay);

    t[65].x = t[63].x - ay / len * 0.1;
    t[65].y = t[63].y + ax / len * 0.1;
  }
  te->points[60] = (CreasePoint) { 600, 800 };
  te->points[64] = (CreasePoint) { 700, 800 };
  te->points[62] = (CreasePoint) { 650, 803 };   /* crossed by 2 px */
  te->points[66] = (CreasePoint) { 651, 801 };
  te->points[61] = (CreasePoint) { 625, 790 };   /* open: left alone */
  te->points[67] = (CreasePoint) { 625, 810 };
  te->points[63] = (CreasePoint) { 675, 800.2 }; /* nearer than the gap, not the target's */
  te->points[65] = (CreasePoint) { 675, 800.4 };
  crease_landmarks_hold_closed (te, tn);
  mid = (803 + 801) / 2.0;
  g_assert_cmpfloat_with_epsilon (te->points[62].y, mid - gap / 2, 1e-9);
  g_assert_cmpfloat_with_epsilon (te->points[66].y, mid + gap / 2, 1e-9);
  g_assert_cmpfloat (te->points[62].x, ==, 650);
  g_assert_cmpfloat (te->points[66].x, ==, 651);
  g_assert_cmpfloat (te->points[61].y, ==, 790);
  g_assert_cmpfloat (te->points[67].y, ==, 810);
  g_assert_cmpfloat (te->points[63].y, ==, 800.2);
  g_assert_cmpfloat (te->points[65].y, ==, 800.4);
  te->points[65].y = 800.22;
  crease_landmarks_hold_closed (te, tn);
  g_assert_cmpfloat_with_epsilon (te->points[63].y, 800.16, 1e-9);
  g_assert_cmpfloat_with_epsilon (te->points[65].y, 800.26, 1e-9);
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/repair/crossed-lips", test_crossed_lips);
  g_test_add_func ("/repair/lost-lip", test_lost_lip);
  g_test_add_func ("/repair/coincident-lids-and-points", test_coincident_lids_and_points);
  g_test_add_func ("/repair/refusals", test_refusals);
  g_test_add_func ("/repair/run-reports-repairs", test_run_reports_repairs);
  g_test_add_func ("/repair/open-onto-closed", test_open_onto_closed);
  g_test_add_func ("/repair/smile-that-folds", test_smile_that_folds);
  g_test_add_func ("/repair/hold-closed", test_hold_closed);
  return g_test_run ();
}
