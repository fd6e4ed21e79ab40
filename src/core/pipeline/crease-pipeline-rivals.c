/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The pipeline's stages for the paper's other rivals, VTC and MD, on DaWF's planes and map. */
#include "config.h"

#include <string.h>

#include "crease-md.h"
#include "crease-pipeline-private.h"
#include "crease-vtc.h"

static void
run_vtc (CreasePipeline *p, const CreaseParams *params, const CreaseImage *se,
         guint64 se_key, CreaseResult *result)
{
  guint64 keys[] = { p->labels_stage.out, p->plane_stage[0].out, p->plane_stage[1].out,
                     p->plane_stage[2].out, se_key };
  gint64 start = g_get_monotonic_time ();

  if (!crease_stage_stale (&p->vtc_stage, keys, 5) && p->vtc_sigma == params->eri_sigma
      && p->vtc_epsilon == params->eri_epsilon)
    return;
  g_clear_pointer (&p->y_vtc, crease_image_unref);
  p->y_vtc = crease_image_new (p->labels_te->width, p->labels_te->height, 1);
  crease_vtc (p->labels_te, crease_image_plane (p->plane[CREASE_ROLE_SN], 0),
              crease_image_plane (se, 0),
              crease_image_plane (p->plane[CREASE_ROLE_TN], 0), params->eri_sigma,
              params->eri_epsilon, p->vtc_gain, crease_image_plane (p->y_vtc, 0));
  p->vtc_sigma = params->eri_sigma;
  p->vtc_epsilon = params->eri_epsilon;
  crease_stage_produced (p, &p->vtc_stage);
  crease_result_add_timing (result, "vtc", crease_ms_since (start));
}

static void
run_md (CreasePipeline *p, const CreaseParams *params, const CreaseImage *se, guint64 se_key,
        CreaseResult *result)
{
  guint64 keys[] = { p->labels_stage.out, p->plane_stage[0].out, p->plane_stage[1].out,
                     p->plane_stage[2].out, se_key };
  gint64 start = g_get_monotonic_time ();

  if (!crease_stage_stale (&p->md_stage, keys, 5) && p->md_sigma == params->eri_sigma
      && p->md_epsilon == params->eri_epsilon && p->md_gain == params->md_gain
      && p->md_width == params->md_width)
    return;
  g_clear_pointer (&p->y_md, crease_image_unref);
  p->y_md = crease_image_new (p->labels_te->width, p->labels_te->height, 1);
  crease_md (p->labels_te, crease_image_plane (p->plane[CREASE_ROLE_SN], 0),
             crease_image_plane (se, 0),
             crease_image_plane (p->plane[CREASE_ROLE_TN], 0), params->eri_sigma,
             params->eri_epsilon, params->md_gain, params->md_width,
             crease_image_plane (p->y_md, 0));
  p->md_sigma = params->eri_sigma;
  p->md_epsilon = params->eri_epsilon;
  p->md_gain = params->md_gain;
  p->md_width = params->md_width;
  crease_stage_produced (p, &p->md_stage);
  crease_result_add_timing (result, "md", crease_ms_since (start));
}

gboolean
crease_pipeline_run_rivals (CreasePipeline *p, CreaseMethods methods,
                            const CreaseParams *params, const CreaseImage *se,
                            CreaseResult *result, GError **error)
{
  guint64 se_key = se == p->se_folds ? p->folds_stage.out : 0;

  if (methods & CREASE_METHOD_VTC)
    {
      run_vtc (p, params, se, se_key, result);
      if (!crease_pipeline_check_finite (p, 2, p->y_vtc, p->vtc_stage.out, "VTC", error))
        return FALSE;
      memcpy (result->vtc_gain, p->vtc_gain, sizeof result->vtc_gain);
    }
  if (methods & CREASE_METHOD_MD)
    {
      run_md (p, params, se, se_key, result);
      if (!crease_pipeline_check_finite (p, 3, p->y_md, p->md_stage.out, "MD", error))
        return FALSE;
    }
  return TRUE;
}

void
crease_pipeline_rivals_free (CreasePipeline *p)
{
  g_clear_pointer (&p->y_vtc, crease_image_unref);
  g_clear_pointer (&p->y_md, crease_image_unref);
}
