/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The range bound on λ_r after a DaWF solve (doc/algorithm.md §5): the result kept within
 * the target's own darkest and lightest around each region, and what still leaves it. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <math.h>
#include <string.h>

#include "crease-error.h"
#include "crease-parallel.h"
#include "crease-pipeline-private.h"
#include "crease-skin.h"

/* Region r of the bounded map: eq. 6's λ(i,j) scaled by @scale[r]. The map is λ_r times
 * the attenuation, so the scaled map is λ_r · scale times the same attenuation. */
static void
scale_map (const CreaseLabels *labels, const float *map, const double scale[CREASE_MAX_REGIONS],
           float *out)
{
  gsize n = (gsize) labels->width * labels->height;

  for (gsize i = 0; i < n; i++)
    out[i] = labels->data[i] ? (float) (map[i] * scale[labels->data[i]]) : 0.0f;
}

static void
warn_outside (CreasePipeline *p, const CreaseParams *params)
{
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    {
      if (!p->range.present[r] || p->outside[r] <= CREASE_RANGE_ALLOWED)
        continue;
      if (!isnan (params->lambda_override[r]))
        crease_warn (p->range_warnings,
                     _("DaWF: region %d leaves the target's own range of light (%.1f %% of "
                       "its pixels darker than %.0f or lighter than %.0f) with λ %.3g set by "
                       "hand: lower its λ"), r, 100.0 * p->outside[r], p->range.lo[r],
                     p->range.hi[r], p->lambda_bounded[r]);
      else
        crease_warn (p->range_warnings,
                     _("DaWF: region %d leaves the target's own range of light (%.1f %% of "
                       "its pixels darker than %.0f or lighter than %.0f) even with its λ "
                       "lowered where it does: it may lie over hair or off the face; "
                       "repaint it there, or lower its λ by hand"),
                     r, 100.0 * p->outside[r], p->range.lo[r], p->range.hi[r]);
    }
}

/* The ranges read only the map, tn and te's landmarks (the skin): a run of a parameter
 * keeps them, and a dab keeps those of the regions whose box it left alone. */
static void
measure_ranges (CreasePipeline *p, const float *tn)
{
  const CreaseLabels *labels = p->labels_te;
  guint64 skin = p->aligned || p->local[CREASE_ROLE_TE] == NULL
                 ? 0 : p->local_stage[CREASE_ROLE_TE].out;
  gboolean same_tn = p->range_tn != 0 && p->range_tn == p->plane_stage[CREASE_ROLE_TN].out;

  if (same_tn && p->range_labels == p->labels_stage.out && p->range_skin == skin)
    return;
  if (skin != 0 && (p->range_skin != skin || p->skin_len != (gsize) labels->width * labels->height))
    {
      g_free (p->skin);
      p->skin_len = (gsize) labels->width * labels->height;
      p->skin = g_malloc (p->skin_len);
      crease_skin_mask (p->local[CREASE_ROLE_TE], labels->width, labels->height, p->skin);
    }
  crease_region_ranges_from (labels, tn, skin ? p->skin : NULL,
                             same_tn && p->range_skin == skin ? &p->range : NULL, &p->range);
  p->range_tn = p->plane_stage[CREASE_ROLE_TN].out;
  p->range_labels = p->labels_stage.out;
  p->range_skin = skin;
}

void
crease_pipeline_measure_ranges (CreasePipeline *p)
{
  measure_ranges (p, crease_image_plane (p->plane[CREASE_ROLE_TN], 0));
}

/* The regions the dip is for: automatic, and still outside. */
static gboolean
dip_wanted (const CreasePipeline *p, const CreaseParams *params,
            gboolean wanted[CREASE_MAX_REGIONS])
{
  gboolean any = FALSE;

  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    {
      wanted[r] = r > 0 && p->range.present[r] && isnan (params->lambda_override[r])
                  && p->outside[r] > CREASE_RANGE_ALLOWED;
      any |= wanted[r];
    }
  return any;
}

/* doc/algorithm.md §5, the dip: where a region still leaves the range with lambda_r no
 * lower than min(lambda_r, 1), its lambda is lowered around the pixels outside only, and
 * the system solved again (the same factorisation), for a few rounds. */
static gboolean
dip (CreasePipeline *p, const CreaseParams *params, const float *sn, const float *se,
     const float *tn, float *py, gboolean *lowered, GError **error)
{
  const CreaseLabels *labels = p->labels_te;
  gboolean wanted[CREASE_MAX_REGIONS];

  for (int round = 0; round < CREASE_RANGE_DIP_ROUNDS && dip_wanted (p, params, wanted); round++)
    {
      if (!*lowered)
        {
          gsize n = (gsize) labels->width * labels->height;

          crease_pipeline_floats (&p->lambda_map_bounded, &p->lambda_map_bounded_len, n);
          memcpy (p->lambda_map_bounded, p->lambda_map, n * sizeof (float));
          *lowered = TRUE;
        }
      if (!crease_region_dip (labels, tn, py, p->dist, &p->range, wanted,
                              p->lambda_map_bounded))
        break;
      if (!crease_dawf_solve_on_bm (p->solver, sn, se, tn, p->lambda_map_bounded, py, error))
        return FALSE;
      crease_region_outside (labels, tn, py, &p->range, p->outside);
    }
  return TRUE;
}

/* The share of each region's pixels whose lambda the dip took below CREASE_RANGE_LOWERED
 * times the region's. */
static void
count_lowered (CreasePipeline *p, const double scale[CREASE_MAX_REGIONS])
{
  const CreaseLabels *labels = p->labels_te;
  gsize n = (gsize) labels->width * labels->height, count[CREASE_MAX_REGIONS] = { 0 };

  for (gsize i = 0; i < n; i++)
    {
      int r = labels->data[i];

      if (r && p->lambda_map_bounded[i] < (float) (CREASE_RANGE_LOWERED * p->lambda_map[i] * scale[r]))
        count[r]++;
    }
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (p->range.present[r])
      p->lowered[r] = (double) count[r] / (double) p->range.count[r];
}

gboolean
crease_pipeline_bound_range (CreasePipeline *p, const CreaseParams *params, const float *sn,
                             const float *se, const float *tn, CreaseImage *y, GError **error)
{
  const CreaseLabels *labels = p->labels_te;
  float *py = crease_image_plane (y, 0);
  double scale[CREASE_MAX_REGIONS];
  gboolean lowered = FALSE;

  g_clear_pointer (&p->range_warnings, g_ptr_array_unref);
  p->range_warnings = g_ptr_array_new_with_free_func (g_free);
  memcpy (p->lambda_bounded, p->lambda_used, sizeof p->lambda_bounded);
  memset (p->lowered, 0, sizeof p->lowered);
  measure_ranges (p, tn);
  crease_region_outside (labels, tn, py, &p->range, p->outside_unbounded);
  memcpy (p->outside, p->outside_unbounded, sizeof p->outside);
  /* Aligned mode is the paper (doc/algorithm.md §8): measured, never bounded. */
  if (p->aligned)
    {
      warn_outside (p, params);
      return TRUE;
    }
  crease_region_bound_scales (labels, tn, py, &p->range, scale);
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    {
      /* Only the amplification is taken back: at λ_r = 1 the source's own fold is mapped,
       * and scaling below that flattened whole regions for a few pixels of a squint. */
      if (p->lambda_used[r] > 0.0)
        scale[r] = MAX (scale[r], MIN (1.0, 1.0 / p->lambda_used[r]));
      if (!isnan (params->lambda_override[r]))
        scale[r] = 1.0;
      lowered |= scale[r] < 1.0;
      p->lambda_bounded[r] = p->lambda_used[r] * scale[r];
    }
  if (lowered)
    {
      crease_pipeline_floats (&p->lambda_map_bounded, &p->lambda_map_bounded_len,
                              (gsize) labels->width * labels->height);
      scale_map (labels, p->lambda_map, scale, p->lambda_map_bounded);
      if (!crease_dawf_solve_on_bm (p->solver, sn, se, tn, p->lambda_map_bounded, py, error))
        return FALSE;
      crease_region_outside (labels, tn, py, &p->range, p->outside);
    }
  if (!dip (p, params, sn, se, tn, py, &lowered, error))
    return FALSE;
  if (lowered)
    count_lowered (p, scale);
  warn_outside (p, params);
  return TRUE;
}

void
crease_pipeline_report_range (CreasePipeline *p, CreaseResult *result)
{
  memcpy (result->lambda_unbounded, p->lambda_used, sizeof result->lambda_unbounded);
  memcpy (result->lambda, p->lambda_bounded, sizeof result->lambda);
  result->range = p->range;
  memcpy (result->outside_unbounded, p->outside_unbounded, sizeof result->outside_unbounded);
  memcpy (result->outside, p->outside, sizeof result->outside);
  memcpy (result->lowered, p->lowered, sizeof result->lowered);
  if (p->range_warnings)
    for (guint i = 0; i < p->range_warnings->len; i++)
      g_ptr_array_add (result->warnings, g_strdup (p->range_warnings->pdata[i]));
}

void
crease_pipeline_range_free (CreasePipeline *p)
{
  g_clear_pointer (&p->lambda_map_bounded, g_free);
  g_clear_pointer (&p->range_warnings, g_ptr_array_unref);
  g_clear_pointer (&p->skin, g_free);
}
