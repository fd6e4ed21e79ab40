/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The pipeline's repairs: landmarks before everything (doc/algorithm.md §1), meshes
 * unfolded by the least landmark change (§3), and what the result reports of them (§9). */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <math.h>
#include <string.h>

#include "crease-error.h"
#include "crease-facebox.h"
#include "crease-lip-refine.h"
#include "crease-mouth.h"
#include "crease-pipeline-private.h"

gboolean
crease_pipeline_run_repairs (CreasePipeline *p, CreaseResult *result, GError **error)
{
  gint64 start = g_get_monotonic_time ();
  gboolean ran = FALSE;

  for (int i = 0; i < 3; i++)
    {
      /* The source expression's upper lip is held against the neutral's (§1). */
      guint64 keys[] = { p->input_landmarks[i].out, p->input_image[i].out,
                         p->input_landmarks[CREASE_ROLE_SN].out, p->input_image[CREASE_ROLE_SN].out };
      CreaseLandmarks *repaired;

      if (!crease_stage_stale (&p->repair_stage[i], keys, i == CREASE_ROLE_SE ? 4 : 2))
        continue;
      g_clear_pointer (&p->repaired[i], crease_landmarks_free);
      g_clear_pointer (&p->input_repairs[i], g_array_unref);
      p->input_repairs[i] = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));
      repaired = crease_landmarks_copy (p->landmarks[i]);
      if (!crease_lips_repair_all (repaired, p->image[i], p->repaired[CREASE_ROLE_SN],
                                   p->image[i]->width, p->image[i]->height,
                                   (CreaseRepairImage) i, p->input_repairs[i], error))
        {
          crease_landmarks_free (repaired);
          crease_stage_invalidate (&p->repair_stage[i]);
          return FALSE;
        }
      p->repaired[i] = repaired;
      crease_stage_produced (p, &p->repair_stage[i]);
      ran = TRUE;
    }
  if (ran)
    crease_result_add_timing (result, "repair", crease_ms_since (start));
  return TRUE;
}

static CreaseMeshRest
rest_of (CreaseRole role)
{
  return role == CREASE_ROLE_TN || role == CREASE_ROLE_TE ? CREASE_MESH_TARGET_GRID
                                                          : CREASE_MESH_OWN_REST;
}

/* The eye distance the unfold limit is measured in: the image's own, F_tn's for te. */
static double
iod_of (CreasePipeline *p, CreaseRole role)
{
  return crease_landmarks_iod (p->repaired[role == CREASE_ROLE_TE ? CREASE_ROLE_TN : role]);
}

static void
clear_mesh (CreasePipeline *p, CreaseRole role)
{
  g_clear_pointer (&p->mesh[role], crease_mesh_free);
  g_clear_pointer (&p->mesh_landmarks[role], crease_landmarks_free);
  g_clear_pointer (&p->mesh_repairs[role], g_array_unref);
}

/* Moves @landmarks and @mesh (either may be NULL) by (@dx, @dy). */
static void
shift (CreaseLandmarks *landmarks, CreaseMesh *mesh, double dx, double dy)
{
  for (int i = 0; landmarks && i < landmarks->n; i++)
    {
      landmarks->points[i].x += dx;
      landmarks->points[i].y += dy;
    }
  for (int v = 0; mesh && v < mesh->n_vertices; v++)
    {
      mesh->vertices[v].x += dx;
      mesh->vertices[v].y += dy;
    }
}

/* The largest distance between the points of @a and @b. */
static double
moved_most (const CreaseLandmarks *a, const CreaseLandmarks *b)
{
  double most = 0;

  for (int i = 0; i < a->n; i++)
    most = MAX (most, hypot (a->points[i].x - b->points[i].x, a->points[i].y - b->points[i].y));
  return most;
}

/* After an unfolding of @moved that kept its points placed by hand failed: when one
 * that may move them unfolds the mesh, the points placed by hand it moves are to blame,
 * and @error (set) is replaced by a message that names them and says what to do; their
 * indices go to p->folded. */
static void
blame_hand (CreasePipeline *p, CreaseRole role, const CreaseLandmarks *moved,
            CreaseMeshRest rest, double iod, GError **error)
{
  g_autoptr (CreaseLandmarks) loose = crease_landmarks_copy (moved);
  g_autoptr (GString) points = g_string_new (NULL);
  CreaseMesh *mesh;
  double most = 0;
  int n = 0, first = -1;

  crease_landmarks_clear_hand (loose);
  mesh = crease_mesh_place_unchecked (p->topology, loose, rest, NULL);
  if (mesh == NULL
      || !crease_mesh_unfold (p->topology, mesh, loose, rest, CREASE_MESH_UNFOLD_LIMIT_IOD * iod,
                              "", NULL, NULL))
    {
      g_clear_pointer (&mesh, crease_mesh_free);
      return;
    }
  crease_mesh_free (mesh);
  g_array_set_size (p->folded, 0);
  for (int i = 0; i < moved->n; i++)
    {
      double d = hypot (loose->points[i].x - moved->points[i].x,
                        loose->points[i].y - moved->points[i].y);

      if (!crease_landmarks_is_hand (moved, i) || d == 0)
        continue;
      g_string_append_printf (points, n++ ? ", %d" : "%d", i);
      g_array_append_val (p->folded, i);
      first = first < 0 ? i : first;
      most = MAX (most, d);
    }
  if (n == 0)
    return;
  g_clear_error (error);
  if (n == 1)
    g_set_error (error, CREASE_ERROR, CREASE_ERROR_FOLD,
                 _("In the %s, landmark %s (%s), placed by hand, folds the mesh: Crease would "
                 "have to move it %.1f px to unfold it, and it does not move points placed "
                 "by hand. Drag it back, or select it in the editor and press R to let "
                 "Crease repair it."),
                 _(crease_role_name (role)), points->str,
                 _(crease_part_name (crease_part_of (first))), most);
  else
    g_set_error (error, CREASE_ERROR, CREASE_ERROR_FOLD,
                 _("In the %s, landmarks %s, placed by hand, fold the mesh: Crease would have "
                 "to move them up to %.1f px to unfold it, and it does not move points "
                 "placed by hand. Drag them back, or select them in the editor and press R "
                 "to let Crease repair them."), _(crease_role_name (role)), points->str, most);
}

/* The mesh of @role placed on @moved (a copy of @landmarks) and unfolded, @moved
 * updated; or NULL with @error. The least change that unfolds a mesh can bring two
 * landmarks together: a target's mouth corner dragged past the inner lip's corner
 * leaves the two 0.12-0.3 px apart on the sources' meshes, under §1's coincidence
 * limit, so that after Apply Repairs §1 separated them along their contour on the next
 * run, which folded the mesh again and repaired the photo again. An input's unfolded
 * landmarks are therefore spread (crease_landmarks_spread: such a pair apart along the
 * line through them) and unfolded again, up to twice, while that stays within the
 * limit: what Apply Repairs writes is then left as it is. (doc/algorithm.md §3 is
 * silent on this.) */
static CreaseMesh *
unfolded_mesh (CreasePipeline *p, CreaseRole role, const CreaseLandmarks *landmarks,
               CreaseLandmarks *moved, CreaseMeshRest rest, double iod, GError **error)
{
  CreaseMesh *mesh = crease_mesh_place_unchecked (p->topology, moved, rest, error);

  if (mesh && !crease_mesh_unfold (p->topology, mesh, moved, rest,
                                   CREASE_MESH_UNFOLD_LIMIT_IOD * iod,
                                   _(crease_role_name (role)), p->folded, error))
    {
      p->folded_role = role;
      g_clear_pointer (&mesh, crease_mesh_free);
      if (crease_landmarks_any_hand (moved))
        blame_hand (p, role, moved, rest, iod, error);
    }
  for (int round = 0; mesh && role != CREASE_ROLE_TE && round < 2; round++)
    {
      g_autoptr (CreaseLandmarks) again = crease_landmarks_copy (moved);
      CreaseMesh *next;

      if (!crease_landmarks_spread (again))
        break;
      next = crease_mesh_place_unchecked (p->topology, again, rest, NULL);
      if (next == NULL
          || !crease_mesh_unfold (p->topology, next, again, rest,
                                  CREASE_MESH_UNFOLD_LIMIT_IOD * iod, "", NULL, NULL)
          || moved_most (again, landmarks) > CREASE_MESH_UNFOLD_LIMIT_IOD * iod)
        {
          g_clear_pointer (&next, crease_mesh_free);
          break;
        }
      crease_mesh_free (mesh);
      mesh = next;
      memcpy (moved->points, again->points, sizeof (CreasePoint) * moved->n);
    }
  return mesh;
}

/* Every mesh, not only the result's, is unfolded by the least landmark change.
 * doc/algorithm.md §3 says the neutral meshes are fold-free after the §1 repairs; on
 * the 240 cross pairs of the 16 London-set faces they are not always (a source's smiling mouth
 * placed on the target's triangulation folds about its upper lip in 11 runs of 240,
 * unfolded by up to 8.6 px, 0.04 IOD; a face 3 px from its frame folds its brows
 * against it), so the
 * source meshes get the same repair, reported under their own image. */
gboolean
crease_pipeline_place_mesh (CreasePipeline *p, CreaseRole role,
                            const CreaseLandmarks *landmarks, const guint64 *keys,
                            GError **error)
{
  CreaseMeshRest rest = rest_of (role);
  double iod = iod_of (p, role);
  g_autoptr (CreaseLandmarks) moved = NULL, grid = NULL;
  CreaseMesh *mesh;

  if (!crease_stage_stale (&p->mesh_stage[role], keys, 3))
    return TRUE;
  clear_mesh (p, role);
  /* tn and te are placed in the triangulation's frame, then moved onto the te grid. */
  grid = crease_landmarks_copy (landmarks);
  if (rest == CREASE_MESH_TARGET_GRID)
    shift (grid, NULL, p->topology_dx, p->topology_dy);
  moved = crease_landmarks_copy (grid);
  mesh = unfolded_mesh (p, role, grid, moved, rest, iod, error);
  if (mesh != NULL && rest == CREASE_MESH_TARGET_GRID)
    {
      shift (NULL, mesh, -p->topology_dx, -p->topology_dy);
      /* A point the unfolding left alone is the input's own, not its round trip. */
      for (int i = 0; i < moved->n; i++)
        if (moved->points[i].x == grid->points[i].x && moved->points[i].y == grid->points[i].y)
          moved->points[i] = landmarks->points[i];
        else
          {
            moved->points[i].x -= p->topology_dx;
            moved->points[i].y -= p->topology_dy;
          }
    }
  if (mesh == NULL)
    {
      crease_stage_invalidate (&p->mesh_stage[role]);
      return FALSE;
    }
  p->mesh_repairs[role] = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));
  crease_repairs_add_moved (p->mesh_repairs[role], (CreaseRepairImage) role, landmarks,
                            moved, iod);
  crease_mesh_quality (p->topology, mesh, &p->inverted[role], &p->min_angle[role]);
  p->mesh[role] = mesh;
  p->mesh_landmarks[role] = g_steal_pointer (&moved);
  crease_stage_produced (p, &p->mesh_stage[role]);
  return TRUE;
}

/* Whether @a and @b (either may be NULL: the topology's own) have the same triangles. */
static gboolean
same_triangles (const CreaseTopology *a, const CreaseTopology *b)
{
  if (a == NULL || b == NULL)
    return a == b;
  return a->n_triangles == b->n_triangles
         && memcmp (a->triangles, b->triangles, sizeof (int) * 3 * a->n_triangles) == 0;
}

void
crease_pipeline_flip_slivers (CreasePipeline *p)
{
  guint64 keys[CREASE_N_ROLES];
  const CreaseMesh *meshes[CREASE_N_ROLES];
  CreaseTopology *flipped;
  gboolean was_flipped = p->warp_topology != NULL, changed;

  for (int r = 0; r < CREASE_N_ROLES; r++)
    {
      keys[r] = p->mesh_stage[r].out;
      meshes[r] = p->mesh[r];
    }
  if (!crease_stage_stale (&p->flip_stage, keys, CREASE_N_ROLES))
    return;
  flipped = crease_topology_flip_slivers (p->topology, meshes, CREASE_N_ROLES, NULL);
  changed = p->flip_stage.out == 0 || !same_triangles (flipped, p->warp_topology);
  if (changed)
    {
      g_clear_pointer (&p->warp_topology, crease_topology_free);
      p->warp_topology = flipped;
    }
  else
    crease_topology_free (flipped);
  /* Each mesh's quality (measured when placed, on the topology's own triangles) on the
   * warp's. */
  if (p->warp_topology || was_flipped)
    for (int r = 0; r < CREASE_N_ROLES; r++)
      crease_mesh_quality (crease_pipeline_warp_topology (p), p->mesh[r], &p->inverted[r],
                           &p->min_angle[r]);
  if (changed)
    crease_stage_produced (p, &p->flip_stage);
}

const CreaseTopology *
crease_pipeline_warp_topology (CreasePipeline *p)
{
  return p->warp_topology ? p->warp_topology : p->topology;
}

static void
append_repairs (GArray *to, const GArray *from)
{
  if (from)
    g_array_append_vals (to, from->data, from->len);
}

/* The lip line's figures, measured again only when a mesh they read moved: a run of a
 * parameter or a dab places no mesh, and measuring costs ~0.7 ms a run. */
static void
report_lip_line (CreasePipeline *p, CreaseResult *result)
{
  gboolean opening = p->mouth_used == CREASE_MOUTH_SOURCE
                     && crease_mouth_opens (p->mesh_landmarks[CREASE_ROLE_TE],
                                            p->mesh_landmarks[CREASE_ROLE_TN]);
  guint64 keys[] = { p->topology_stage.out, p->mesh_stage[CREASE_ROLE_TN].out,
                     p->mesh_stage[CREASE_ROLE_TE].out, p->repair_stage[CREASE_ROLE_TN].out,
                     p->flip_stage.out, opening };

  if (crease_stage_stale (&p->lip_line_stage, keys, G_N_ELEMENTS (keys)))
    {
      crease_lip_line_measure (crease_pipeline_warp_topology (p), p->mesh[CREASE_ROLE_TN],
                               p->mesh[CREASE_ROLE_TE], iod_of (p, CREASE_ROLE_TN), opening,
                               &p->lip_line);
      crease_stage_produced (p, &p->lip_line_stage);
    }
  result->lip_line = p->lip_line;
}

void
crease_pipeline_report_geometry (CreasePipeline *p, CreaseResult *result)
{
  g_array_set_size (result->repairs, 0);
  if (p->aligned)
    {
      result->mesh_inverted = 0;
      result->mesh_min_angle_deg = NAN;
      result->lip_line.kink_deg = result->lip_line.turn_deg = NAN;
      result->lip_line.kink_near = -1;
      return;
    }
  /* The landmarks each input's mesh was placed on: the §1 repairs and any unfolding of
   * that mesh applied, what the editor's Apply Repairs writes into the document. */
  for (int i = 0; i < 3; i++)
    {
      append_repairs (result->repairs, p->input_repairs[i]);
      g_clear_pointer (&result->landmarks_used[i], crease_landmarks_free);
      result->landmarks_used[i] = crease_landmarks_copy (p->mesh_landmarks[i]);
      /* Placed in the face box's coordinates: back into the image's. */
      crease_landmarks_from_box (result->landmarks_used[i], &p->box[i]);
    }
  result->mesh_inverted = 0;
  result->mesh_min_angle_deg = INFINITY;
  for (int r = 0; r < CREASE_N_ROLES; r++)
    {
      append_repairs (result->repairs, p->mesh_repairs[r]);
      result->mesh_inverted += p->inverted[r];
      result->mesh_min_angle_deg = MIN (result->mesh_min_angle_deg, p->min_angle[r]);
    }
  report_lip_line (p, result);
  g_clear_pointer (&result->landmarks_te, crease_landmarks_free);
  result->landmarks_te = crease_landmarks_copy (p->mesh_landmarks[CREASE_ROLE_TE]);
  /* The meshes are placed in the face boxes' coordinates: back into F_tn's. */
  crease_landmarks_from_box (result->landmarks_te, &p->box[CREASE_ROLE_TN]);
}

void
crease_pipeline_drop_repairs (CreasePipeline *p)
{
  for (int i = 0; i < 3; i++)
    {
      g_clear_pointer (&p->repaired[i], crease_landmarks_free);
      g_clear_pointer (&p->input_repairs[i], g_array_unref);
      crease_stage_invalidate (&p->repair_stage[i]);
    }
  for (int r = 0; r < CREASE_N_ROLES; r++)
    {
      g_clear_pointer (&p->mesh_landmarks[r], crease_landmarks_free);
      g_clear_pointer (&p->mesh_repairs[r], g_array_unref);
    }
}
