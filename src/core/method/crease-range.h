/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §5: the target's own range of lighting around each region, how much of a
 * result leaves it, and the bound on an automatic lambda_r that keeps a result inside. */
#pragma once

#include "crease-regions.h"

G_BEGIN_DECLS

/* A result may pass the range by this share of its width (at least 2 grey levels) before a
 * pixel counts as outside. */
#define CREASE_RANGE_TOLERANCE 0.1
/* The share of a region's pixels that may lie outside (isolated pixels, noise) before the
 * region is said to leave its range; the bound aims at half of it, so that rounding in the
 * second solve does not put the region back over. */
#define CREASE_RANGE_ALLOWED 0.002

typedef struct {
  gboolean present[CREASE_MAX_REGIONS];
  double lo[CREASE_MAX_REGIONS];       /* P1 of tn around region r */
  double hi[CREASE_MAX_REGIONS];       /* P99 of tn around region r */
  gsize count[CREASE_MAX_REGIONS];     /* pixels of region r */
  CreaseBox around[CREASE_MAX_REGIONS];   /* where lo and hi were measured */
} CreaseRanges;

/* The range of @tn around every region of @labels: its P1 and P99 over the region's
 * bounding box grown by the box's larger side on each side (clamped to the grid). */
void crease_region_ranges (const CreaseLabels *labels, const float *tn, CreaseRanges *ranges);
/* That grown box of a region's bounding box @box, on a @width × @height grid. */
void crease_region_range_box (const CreaseBox *box, int width, int height, CreaseBox *out);
/* The same, on the pixels of each box where @skin (nullable: all) is set, unless they are
 * under a fifth of the box; measured again only for the regions whose box moved since
 * @last, found on the same @tn and @skin (nullable: all are measured). @last may be
 * @ranges. */
void crease_region_ranges_from (const CreaseLabels *labels, const float *tn,
                                const guint8 *skin, const CreaseRanges *last,
                                CreaseRanges *ranges);

/* Per region, the share of its pixels where @y is darker than min(lo, tn) or lighter than
 * max(hi, tn) by more than CREASE_RANGE_TOLERANCE · (hi − lo)
 * (0 where absent). */
void crease_region_outside (const CreaseLabels *labels, const float *tn, const float *y,
                            const CreaseRanges *ranges, double outside[CREASE_MAX_REGIONS]);

/* Per region that leaves its range (more than CREASE_RANGE_ALLOWED of its pixels outside),
 * the largest s in [0, 1] for which tn + s (y - tn) leaves at most half that outside (as crease_region_outside counts
 * them); 1 for regions absent or already inside. The DaWF solution is linear in lambda_r, so
 * a region solved alone and scaled by s is exactly this. */
void crease_region_bound_scales (const CreaseLabels *labels, const float *tn, const float *y,
                                 const CreaseRanges *ranges, double scale[CREASE_MAX_REGIONS]);

/* A dip aims this far inside the edge, so that the pixels next to it, lowered less, follow. */
#define CREASE_RANGE_DIP_AIM 0.9
/* The rounds of dips after the bound on lambda_r. */
#define CREASE_RANGE_DIP_ROUNDS 4
/* A pixel counts as lowered when the dip took its λ this far below the region's: the dip
 * rises back over twice the region's half-width, and counting any lowering at all counted
 * that shallow tail too (030 -> 092's region 1: 49 %, by this measure 34 %). */
#define CREASE_RANGE_LOWERED 0.95

/* doc/algorithm.md §5, the dip: for each @wanted region, multiplies the lambda map @field on
 * its pixels by a dip around those where @y leaves the range, so that the result solved with
 * it comes back inside there and keeps lambda elsewhere. At an outside pixel p the dip is
 * CREASE_RANGE_DIP_AIM times the scale s_p at which tn + s_p (y - tn) reaches the edge, and
 * it rises to 1 by 1/rho a pixel, rho twice the largest distance @dist inside the region
 * (its half-width: the dip spans the fold's width). Returns whether any pixel was lowered. */
gboolean crease_region_dip (const CreaseLabels *labels, const float *tn, const float *y,
                            const float *dist, const CreaseRanges *ranges,
                            const gboolean wanted[CREASE_MAX_REGIONS], float *field);

G_END_DECLS
