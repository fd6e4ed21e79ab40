/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests that a result's closed mouth keeps its mesh whole (doc/algorithm.md §2 and §3): a
 * closed smile onto a closed target mouth, whose small change of gap would close the
 * target's line between the lips into slivers inside the mouth. */
#include "config.h"

#include <math.h>

#include "crease-mesh.h"
#include "crease-repair.h"
#include "crease-tent.h"
#include "crease-transfer.h"
#include "test-util.h"

#define SIDE TEST_FACE_SIDE

typedef CreaseLandmarks *(*TransferFunc) (const CreaseLandmarks *, const CreaseLandmarks *,
                                          const CreaseLandmarks *, GPtrArray *, GError **);

/* The distance between @upper and @lower across the axis 60 → 64 (positive: open). */
static double
inner_gap (const CreaseLandmarks *l, int upper, int lower)
{
  const CreasePoint *p = l->points;
  double ax = p[64].x - p[60].x, ay = p[64].y - p[60].y, len = hypot (ax, ay);

  return ((p[lower].x - p[upper].x) * -ay + (p[lower].y - p[upper].y) * ax) / len;
}

/* 136's smile keeps its lips closed, 0.016 IOD apart where its neutral's are 0.018 (dlib's
 * landmarks, repaired as the pipeline does): that small closing, added to the closed
 * mouths of 030 and 119 (held 0.01 IOD apart), put the result's inner lip pairs nearly on
 * each other, and the triangles inside the mouth between the inner lip's two chains of
 * vertices became needles: 0.78° and 0.76° on these pairs in the pipeline. Every form of
 * eq. 1 must leave the result's pairs at least the closed gap apart, and the result's
 * mesh without a triangle under 1°. */
static void
test_closed_onto_closed (void)
{
  static const char *const targets[] = { "neutral/030.pts", "neutral/119.pts" };
  static const TransferFunc transfers[] = {
    crease_transfer_motion, crease_transfer, crease_tent_transfer,
  };
  static const int pairs[][2] = { { 61, 67 }, { 62, 66 }, { 63, 65 } };
  g_autoptr (CreaseLandmarks) sn = load_face_repaired ("neutral/136.pts", CREASE_REPAIR_SOURCE_NEUTRAL);
  g_autoptr (CreaseLandmarks) se = load_face_repaired ("smiling/136.pts",
                                             CREASE_REPAIR_SOURCE_EXPRESSION);

  for (guint t = 0; t < G_N_ELEMENTS (targets); t++)
    {
      g_autoptr (CreaseLandmarks) tn = load_face_repaired (targets[t], CREASE_REPAIR_TARGET_NEUTRAL);
      g_autoptr (GError) error = NULL;
      g_autoptr (CreaseTopology) topo = crease_topology_build (tn, SIDE, SIDE, &error);
      double gap = CREASE_CLOSED_GAP * crease_landmarks_iod (tn);

      g_assert_no_error (error);
      for (guint f = 0; f < G_N_ELEMENTS (transfers); f++)
        {
          g_autoptr (CreaseLandmarks) te = transfers[f] (sn, se, tn, NULL, &error);
          g_autoptr (CreaseMesh) mesh = NULL;
          double least;
          int inverted;

          g_assert_no_error (error);
          for (guint k = 0; k < G_N_ELEMENTS (pairs); k++)
            {
              double d = inner_gap (te, pairs[k][0], pairs[k][1]);

              g_test_message ("136 onto %s, transfer %u: pair %d/%d %.3f px apart (gap %.3f)",
                              targets[t], f, pairs[k][0], pairs[k][1], d, gap);
              g_assert_cmpfloat (d, >=, gap * (1 - 1e-9));
            }
          mesh = crease_mesh_place (topo, te, CREASE_MESH_TARGET_GRID, "result", &error);
          g_assert_no_error (error);
          crease_mesh_quality (topo, mesh, &inverted, &least);
          g_test_message ("136 onto %s, transfer %u: smallest angle %.3f deg", targets[t], f,
                          least);
          g_assert_cmpint (inverted, ==, 0);
          g_assert_cmpfloat (least, >=, 1.0);
        }
    }
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/closed-mouth/closed-onto-closed", test_closed_onto_closed);
  return g_test_run ();
}
