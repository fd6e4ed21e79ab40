/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests the triangulation the warp uses (doc/algorithm.md §3, "Slivers of the result"):
 * the edges under a result's sliver flipped, every mesh still fold-free on it, the te grid
 * covered once, the placement unchanged, a mesh without slivers left alone. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-mesh.h"
#include "crease-mesh-private.h"
#include "crease-repair.h"
#include "crease-transfer.h"
#include "test-util.h"

#define SIDE TEST_FACE_SIDE

/* @l's mesh, unfolded as the pipeline does (the lowered peak folds the source
 * expression's mesh by half a pixel), @l updated. */
static CreaseMesh *
place (CreaseTopology *topo, CreaseLandmarks *l, CreaseMeshRest rest)
{
  g_autoptr (GError) error = NULL;
  CreaseMesh *mesh = crease_mesh_place_unchecked (topo, l, rest, &error);

  g_assert_no_error (error);
  g_assert_true (crease_mesh_unfold (topo, mesh, l, rest, 0.01 * crease_landmarks_iod (l),
                                     "mesh", NULL, &error));
  g_assert_no_error (error);
  return mesh;
}

static double
least_angle (const CreaseTopology *topo, const CreaseMesh *mesh)
{
  double least;
  int inverted;

  crease_mesh_quality (topo, mesh, &inverted, &least);
  g_assert_cmpint (inverted, ==, 0);
  return least;
}

/* Each pixel centre of the te grid lies in exactly one triangle of @topo on @te. */
static void
assert_covered_once (const CreaseTopology *topo, const CreaseMesh *te)
{
  g_autofree guint8 *count = crease_warp_coverage (topo, te, SIDE, SIDE);

  for (gsize i = 0; i < (gsize) SIDE * SIDE; i++)
    if (count[i] != 1)
      g_error ("pixel (%d, %d) is covered %d times", (int) (i % SIDE), (int) (i / SIDE),
               count[i]);
}

/* 136's neutral as its own expression but with the Cupid's bow's peak 50 lowered 8 px: the
 * motion brings 030's and 119's peak nearly onto the line of its neighbours, three
 * consecutive vertices of the outer lip's chain in line (as 140's smile does to 042's), a
 * triangle under 1° in the result's mesh (0.47° and 0.87° here; 0.14° and 0.12° in the
 * pipeline, on the face boxes, after the repairs). */
static void
test_bow_straightened (void)
{
  static const char *const targets[] = { "neutral/030.pts", "neutral/119.pts" };
  g_autoptr (CreaseLandmarks) sn = load_face_repaired ("neutral/136.pts", CREASE_REPAIR_SOURCE_NEUTRAL);
  g_autoptr (CreaseLandmarks) se = crease_landmarks_copy (sn);

  se->points[50].y += 8;
  for (guint t = 0; t < G_N_ELEMENTS (targets); t++)
    {
      g_autoptr (CreaseLandmarks) tn = load_face_repaired (targets[t], CREASE_REPAIR_TARGET_NEUTRAL);
      g_autoptr (CreaseLandmarks) te = NULL;
      g_autoptr (GError) error = NULL;
      g_autoptr (CreaseTopology) topo = crease_topology_build (tn, SIDE, SIDE, &error);
      g_autoptr (CreaseTopology) flipped = NULL, again = NULL;
      g_autoptr (CreaseMesh) te_again = NULL;
      CreaseMesh *meshes[4];
      double before, after;
      int n_flipped = 0, n_again = -1, changed = 0;

      g_assert_no_error (error);
      te = crease_transfer_motion (sn, se, tn, NULL, &error);
      g_assert_no_error (error);
      meshes[0] = place (topo, sn, CREASE_MESH_OWN_REST);
      meshes[1] = place (topo, se, CREASE_MESH_OWN_REST);
      meshes[2] = place (topo, tn, CREASE_MESH_TARGET_GRID);
      meshes[3] = place (topo, te, CREASE_MESH_TARGET_GRID);
      before = least_angle (topo, meshes[3]);
      g_assert_cmpfloat (before, <, 1.0);

      flipped = crease_topology_flip_slivers (topo, (const CreaseMesh *const *) meshes, 4,
                                              &n_flipped);
      g_assert_nonnull (flipped);
      g_assert_cmpint (flipped->n_triangles, ==, topo->n_triangles);
      after = G_MAXDOUBLE;
      for (int m = 0; m < 4; m++)
        after = MIN (after, least_angle (flipped, meshes[m]));
      g_test_message ("136 (bow lowered) onto %s: smallest angle %.3f -> %.3f deg, %d flips",
                      targets[t], before, after, n_flipped);
      g_assert_cmpfloat (after, >=, 1.0);
      assert_covered_once (flipped, meshes[3]);
      assert_covered_once (flipped, meshes[2]);

      /* Only the slivers' quads changed. */
      for (int k = 0; k < 3 * topo->n_triangles; k++)
        changed += flipped->triangles[k] != topo->triangles[k];
      g_assert_cmpint (changed, >, 0);
      g_assert_cmpint (changed, <=, 6 * n_flipped);
      /* The same elastic model: a mesh placed on the copy is the same to the bit. */
      te_again = crease_mesh_place (flipped, te, CREASE_MESH_TARGET_GRID, "result", &error);
      g_assert_no_error (error);
      g_assert_cmpmem (te_again->vertices, sizeof (CreasePoint) * te_again->n_vertices,
                       meshes[3]->vertices, sizeof (CreasePoint) * meshes[3]->n_vertices);
      /* Nothing is left to flip, and a mesh without slivers is left alone. */
      again = crease_topology_flip_slivers (flipped, (const CreaseMesh *const *) meshes, 4,
                                            &n_again);
      g_assert_null (again);
      g_assert_cmpint (n_again, ==, 0);
      g_assert_cmpfloat (least_angle (topo, meshes[2]), >=, 1.0);
      g_assert_null (crease_topology_flip_slivers (topo, (const CreaseMesh *const *) &meshes[2],
                                                   1, NULL));
      for (int m = 0; m < 4; m++)
        crease_mesh_free (meshes[m]);
    }
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/flip/bow-straightened", test_bow_straightened);
  return g_test_run ();
}
