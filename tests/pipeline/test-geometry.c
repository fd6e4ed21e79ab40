/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The geometries (doc/algorithm.md §2 and §13) on the five test pairs: the tent geometry
 * runs fold-free with no unfolding repair, moves the landmarks otherwise than eq. 1, and
 * switching back to DaWF in the same pipeline gives DaWF's result to the byte; the motion
 * form leaves the target as it is when the source does not move. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-pipeline.h"
#include "test-util.h"

static CreaseResult *
run (CreasePipeline *p, const CreaseInputs *in, CreaseGeometry geometry)
{
  g_autoptr (GError) error = NULL;
  CreaseInputs copy = *in;
  CreaseResult *r;

  copy.params.geometry = geometry;
  r = crease_pipeline_run (p, &copy, CREASE_METHOD_DAWF, CREASE_RUN_EXACT, NULL, &error);
  g_assert_no_error (error);
  g_assert_nonnull (r);
  g_assert_cmpint (r->geometry, ==, geometry);
  return r;
}

static void
check_pair (const char *src, const char *dst)
{
  g_autoptr (CreasePipeline) p = crease_pipeline_new ();
  g_autoptr (CreaseResult) dawf = NULL, tent = NULL, again = NULL;
  g_autoptr (GBytes) dawf_png = NULL, again_png = NULL;
  CreaseInputs in;
  double iod, moved = 0.0;

  test_load_pair (src, dst, FALSE, &in);
  dawf = run (p, &in, CREASE_GEOMETRY_DAWF);
  tent = run (p, &in, CREASE_GEOMETRY_TENT);
  again = run (p, &in, CREASE_GEOMETRY_DAWF);

  g_assert_cmpint (tent->mesh_inverted, ==, 0);
  for (guint i = 0; i < tent->repairs->len; i++)
    g_assert_cmpint (g_array_index (tent->repairs, CreaseRepair, i).image, !=,
                     CREASE_REPAIR_RESULT);
  for (guint i = 0; i < tent->warnings->len; i++)
    g_assert_null (strstr (g_ptr_array_index (tent->warnings, i), "tent geometry"));
  iod = crease_landmarks_iod (in.landmarks[CREASE_ROLE_TN]);
  for (int i = 0; i < tent->landmarks_te->n; i++)
    moved = MAX (moved, hypot (tent->landmarks_te->points[i].x - dawf->landmarks_te->points[i].x,
                               tent->landmarks_te->points[i].y - dawf->landmarks_te->points[i].y));
  g_test_message ("%s -> %s: tent landmarks up to %.4f IOD from eq. 1's; CorD %.4f (DaWF "
                  "geometry %.4f)", src, dst, moved / iod, tent->cord_dawf.overall,
                  dawf->cord_dawf.overall);
  g_assert_cmpfloat (moved, >, 0.01 * iod);

  dawf_png = test_encode_dawf (dawf);
  again_png = test_encode_dawf (again);
  g_assert_true (g_bytes_equal (dawf_png, again_png));
  g_assert_true (crease_landmarks_equal (dawf->landmarks_te, again->landmarks_te));
  crease_inputs_clear (&in);
}

static void
test_pairs (void)
{
  static const char *const pairs[][2] = {
    { "136", "002" }, { "092", "030" }, { "119", "136" }, { "030", "119" }, { "002", "092" },
  };

  for (guint i = 0; i < G_N_ELEMENTS (pairs); i++)
    check_pair (pairs[i][0], pairs[i][1]);
}

/* The source's neutral photo as its expression too (no motion at all), 136 onto 002: the
 * motion form leaves V_te = V_tn to the bit and the result is F_tn's own pixels; the
 * paper's eq. 1 moves 002's landmarks (the jaw most) and its pixels with them. */
static void
test_no_motion (void)
{
  g_autoptr (CreasePipeline) p = crease_pipeline_new ();
  g_autoptr (CreaseResult) motion = NULL, dawf = NULL;
  g_autoptr (GBytes) png = NULL;
  g_autoptr (CreaseImage) img = NULL;
  g_autoptr (GError) error = NULL;
  CreaseInputs in;
  double moved = 0.0;
  gsize len;
  const guint8 *data;

  test_load_pair ("136", "002", FALSE, &in);
  crease_image_unref (in.image[CREASE_ROLE_SE]);
  in.image[CREASE_ROLE_SE] = crease_image_ref (in.image[CREASE_ROLE_SN]);
  crease_landmarks_free (in.landmarks[CREASE_ROLE_SE]);
  in.landmarks[CREASE_ROLE_SE] = crease_landmarks_copy (in.landmarks[CREASE_ROLE_SN]);

  motion = run (p, &in, CREASE_GEOMETRY_MOTION);
  g_assert_true (crease_landmarks_equal (motion->landmarks_te,
                                         motion->landmarks_used[CREASE_ROLE_TN]));
  png = test_encode_dawf (motion);
  data = g_bytes_get_data (png, &len);
  img = crease_image_load_data (data, len, "result.png", &error);
  g_assert_no_error (error);
  assert_images_same_bytes (img, in.image[CREASE_ROLE_TN], "no motion against the target");

  dawf = run (p, &in, CREASE_GEOMETRY_DAWF);
  for (int i = 0; i < dawf->landmarks_te->n; i++)
    moved = MAX (moved, hypot (dawf->landmarks_te->points[i].x - motion->landmarks_te->points[i].x,
                               dawf->landmarks_te->points[i].y - motion->landmarks_te->points[i].y));
  g_test_message ("no motion: eq. 1 as the paper writes it moves 002's landmarks up to %.2f px",
                  moved);
  g_assert_cmpfloat (moved, >, 5.0);
  crease_inputs_clear (&in);
}

/* 136's neutral as its expression too, its Cupid's bow's peak 50 lowered 8 px: the motion
 * brings 030's peak nearly onto the line of its neighbours, and the result's mesh had a
 * triangle of 0.14° there. The warp's triangulation flips it away (doc/algorithm.md §3),
 * and a pipeline that ran other inputs first gives the same result to the byte. */
static void
test_bow_straightened (void)
{
  g_autoptr (CreasePipeline) fresh = crease_pipeline_new (), used = crease_pipeline_new ();
  g_autoptr (CreaseResult) plain = NULL, bow = NULL, again = NULL;
  g_autoptr (GBytes) bow_png = NULL, again_png = NULL;
  CreaseInputs in, flat;

  test_load_pair ("136", "030", FALSE, &in);
  crease_image_unref (in.image[CREASE_ROLE_SE]);
  in.image[CREASE_ROLE_SE] = crease_image_ref (in.image[CREASE_ROLE_SN]);
  crease_landmarks_free (in.landmarks[CREASE_ROLE_SE]);
  in.landmarks[CREASE_ROLE_SE] = crease_landmarks_copy (in.landmarks[CREASE_ROLE_SN]);
  flat = in;
  flat.landmarks[CREASE_ROLE_SE] = crease_landmarks_copy (in.landmarks[CREASE_ROLE_SE]);
  flat.landmarks[CREASE_ROLE_SE]->points[50].y += 8;

  bow = run (fresh, &flat, CREASE_GEOMETRY_MOTION);
  g_test_message ("136 (bow lowered) onto 030: smallest angle %.3f deg",
                  bow->mesh_min_angle_deg);
  g_assert_cmpint (bow->mesh_inverted, ==, 0);
  g_assert_cmpfloat (bow->mesh_min_angle_deg, >=, 1.0);

  plain = run (used, &in, CREASE_GEOMETRY_MOTION);
  again = run (used, &flat, CREASE_GEOMETRY_MOTION);
  bow_png = test_encode_dawf (bow);
  again_png = test_encode_dawf (again);
  g_assert_true (g_bytes_equal (bow_png, again_png));
  g_assert_cmpfloat (again->mesh_min_angle_deg, ==, bow->mesh_min_angle_deg);
  crease_landmarks_free (flat.landmarks[CREASE_ROLE_SE]);
  crease_inputs_clear (&in);
}

/* The names, strictly: only the three. */
static void
test_names (void)
{
  CreaseGeometry g = CREASE_GEOMETRY_DAWF;

  g_assert_true (crease_geometry_parse ("tent", &g));
  g_assert_cmpint (g, ==, CREASE_GEOMETRY_TENT);
  g_assert_true (crease_geometry_parse ("dawf", &g));
  g_assert_cmpint (g, ==, CREASE_GEOMETRY_DAWF);
  g_assert_true (crease_geometry_parse ("motion", &g));
  g_assert_cmpint (g, ==, CREASE_GEOMETRY_MOTION);
  for (guint i = 0; i < 6; i++)
    {
      static const char *const bad[] = { "Tent", "tent ", "", "vtc", "auto", "Motion" };
      g = CREASE_GEOMETRY_TENT;
      g_assert_false (crease_geometry_parse (bad[i], &g));
      g_assert_cmpint (g, ==, CREASE_GEOMETRY_TENT);
    }
  g_assert_false (crease_geometry_parse (NULL, &g));
  g_assert_cmpstr (crease_geometry_name (CREASE_GEOMETRY_TENT), ==, "tent");
  g_assert_cmpstr (crease_geometry_name (CREASE_GEOMETRY_DAWF), ==, "dawf");
  g_assert_cmpstr (crease_geometry_name (CREASE_GEOMETRY_MOTION), ==, "motion");
  g_assert_cmpstr (crease_geometry_label (CREASE_GEOMETRY_MOTION), ==, "Motion");
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/geometry/names", test_names);
  g_test_add_func ("/geometry/pairs", test_pairs);
  g_test_add_func ("/geometry/no-motion", test_no_motion);
  g_test_add_func ("/geometry/bow-straightened", test_bow_straightened);
  return g_test_run ();
}
