/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Suggested regions' D on the pair the mapping uses: F_sn carried onto F_se by the mesh, then densely aligned. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-facebox.h"
#include "crease-flow.h"
#include "crease-mesh.h"
#include "crease-suggest.h"
#include "crease-warp.h"

static CreaseImage *
luma_image (const CreaseImage *image)
{
  if (image->channels == 1)
    return crease_image_copy (image);
  /* The whole frame's Y as floats (4 bytes a pixel, while a suggestion runs): the
   * neutral's mesh may reach anywhere in its frame. Of either kind, crease_image_luma()'s
   * floats. */
  return crease_image_crop_yuv (image, &(CreaseRect) { 0, 0, image->width, image->height },
                                FALSE);
}

/* F_sn's luma on the box (@x0, @y0, @width x @height) of F_se's grid through the
 * landmark mesh (doc/algorithm.md §3, the box in the place of F_tn's grid, so that the
 * result does not depend on where the face is in its frame), or NULL where the
 * neutral's mesh folds beyond repair. */
static CreaseImage *
warp_neutral (const CreaseImage *sn_y, const CreaseLandmarks *sn_lm, int x0, int y0, int width,
              int height, const CreaseLandmarks *se_lm)
{
  CreaseRect box = { x0, y0, width, height };
  g_autoptr (CreaseTopology) topology = NULL;
  g_autoptr (CreaseLandmarks) se_box = crease_landmarks_to_box (se_lm, &box);
  g_autoptr (CreaseWarpMap) map = NULL;

  /* Without the lip curves: with them the chin's beard under the lip cancels better
   * on 092, but the regions found there no longer follow its nasolabial fold
   * (/suggest/stubbled-aligned); the suggestion is tuned on the plain mesh. */
  topology = crease_topology_build_full (se_box, width, height, CREASE_TOPOLOGY_PLAIN, NULL);
  if (topology)
    map = crease_warp_map_unfolded (topology, se_box, "", sn_lm, "", width, height, NULL);
  return map ? crease_warp_image (sn_y, map) : NULL;
}

float *
crease_suggest_aligned_difference (const CreaseImage *sn, const CreaseLandmarks *sn_lm,
                                   const CreaseImage *se, const CreaseLandmarks *se_lm,
                                   int x0, int y0, int x1, int y1)
{
  g_autoptr (CreaseImage) sn_y = NULL, se_y = NULL, warped = NULL;
  g_autofree float *fixed = NULL, *aligned = NULL;
  int W = se->width, H = se->height, w = x1 - x0, h = y1 - y0;
  double iod = crease_landmarks_iod (se_lm);
  const float *plane;

  g_return_val_if_fail (sn && sn_lm && se && se_lm, NULL);
  g_return_val_if_fail (0 <= x0 && x0 < x1 && x1 <= W && 0 <= y0 && y0 < y1 && y1 <= H, NULL);
  sn_y = luma_image (sn);
  warped = warp_neutral (sn_y, sn_lm, x0, y0, w, h, se_lm);
  if (warped == NULL)
    return NULL;
  se_y = luma_image (se);
  plane = crease_image_plane (se_y, 0);
  fixed = g_new (float, (gsize) w * h);
  for (int y = 0; y < h; y++)
    memcpy (fixed + (gsize) y * w, plane + (gsize) (y0 + y) * W + x0, w * sizeof (float));
  aligned = g_new (float, (gsize) w * h);
  crease_flow_align (fixed, crease_image_plane (warped, 0), aligned, w, h, 0, 0, w, h,
                     CREASE_FLOW_ALPHA, MAX (CREASE_FLOW_MIN_PX, CREASE_FLOW_MAX_IOD * iod));
  for (gsize i = 0; i < (gsize) w * h; i++)
    fixed[i] -= aligned[i];
  return g_steal_pointer (&fixed);
}
