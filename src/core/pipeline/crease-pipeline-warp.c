/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The pipeline's warp stage: the maps from the te mesh to each photo's mesh, and the
 * planes resampled through them. */
#include "config.h"

#include "crease-pipeline-private.h"

/* The maps whose meshes changed, together (one rasterisation of te). The whole grid every
 * time: the mesh placement is global (a least-squares similarity onto all the landmarks,
 * then an elastic solve), so one landmark moved moves nearly every vertex. */
static void
run_maps (CreasePipeline *p)
{
  const CreaseRect *tn = &p->box[CREASE_ROLE_TN];
  CreaseWarpMap *maps[3];
  const CreaseMesh *srcs[3];
  int which[3], n = 0;

  for (int i = 0; i < 3; i++)
    {
      guint64 keys[] = { p->mesh_stage[i].out, p->mesh_stage[CREASE_ROLE_TE].out,
                         p->flip_stage.out };

      if (!crease_stage_stale (&p->map_stage[i], keys, 3))
        continue;
      if (p->map[i] == NULL || p->map[i]->width != tn->width || p->map[i]->height != tn->height)
        {
          g_clear_pointer (&p->map[i], crease_warp_map_free);
          p->map[i] = crease_warp_map_alloc (tn->width, tn->height);
        }
      maps[n] = p->map[i];
      srcs[n] = p->mesh[i];
      which[n++] = i;
    }
  if (n == 0)
    return;
  crease_warp_maps_update (maps, srcs, n, crease_pipeline_warp_topology (p),
                           p->mesh[CREASE_ROLE_TE]);
  for (int k = 0; k < n; k++)
    crease_stage_produced (p, &p->map_stage[which[k]]);
}

void
crease_pipeline_run_warps (CreasePipeline *p, CreaseResult *result)
{
  const CreaseRect *tn = &p->box[CREASE_ROLE_TN];
  gint64 start = g_get_monotonic_time ();
  gboolean ran = FALSE;
  guint64 identity = p->intensity == 0.0;

  run_maps (p);
  for (int i = 0; i < 3; i++)
    {
      guint64 keys[] = { p->map_stage[i].out, p->yuv_stage[i].out, identity };

      if (identity && i == CREASE_ROLE_TN)
        {
          /* At intensity 0, V_te is V_tn: F_tn's warp is the identity, taken as such so
           * that the result is F_tn to the bit. */
          if (crease_stage_stale (&p->warped_stage[i], keys, 3))
            {
              if (p->plane[i] == p->warped[i])
                g_clear_pointer (&p->plane[i], crease_image_unref);
              g_clear_pointer (&p->warped[i], crease_image_unref);
              p->warped[i] = crease_image_ref (p->yuv[i]);
              crease_stage_produced (p, &p->warped_stage[i]);
            }
          continue;
        }
      if (crease_stage_stale (&p->warped_stage[i], keys, 3))
        {
          CreaseImage *plane;

          /* The plane used is rebuilt from this one: let go of it so that the buffer
           * can be rewritten in place. */
          if (p->plane[i] == p->warped[i])
            g_clear_pointer (&p->plane[i], crease_image_unref);
          plane = crease_pipeline_writable (&p->warped[i], tn->width, tn->height,
                                            p->yuv[i]->channels);
          crease_warp_image_into (p->yuv[i], p->map[i], plane);
          crease_stage_produced (p, &p->warped_stage[i]);
          ran = TRUE;
        }
    }
  if (ran)
    crease_result_add_timing (result, "warp", crease_ms_since (start));
}
