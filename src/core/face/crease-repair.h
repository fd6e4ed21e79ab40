/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §1 and §9: landmark repairs (crossed or coincident contours), the
 * refusals, and the repair records every report carries. */
#pragma once

#include "crease-landmarks.h"

G_BEGIN_DECLS

/* Which image a repair changed; the same numbering as CreaseRole (SN, SE, TN, TE). */
typedef enum {
  CREASE_REPAIR_SOURCE_NEUTRAL,
  CREASE_REPAIR_SOURCE_EXPRESSION,
  CREASE_REPAIR_TARGET_NEUTRAL,
  CREASE_REPAIR_RESULT,
  CREASE_N_REPAIR_IMAGES
} CreaseRepairImage;

/* One repair (doc/algorithm.md §9): the landmarks of one part of one image that were
 * moved, in increasing order, and the largest displacement among them. */
typedef struct {
  CreaseRepairImage image;
  CreasePart part;
  int n_landmarks;
  int landmarks[CREASE_N_FULL];
  double moved_px;
  double moved_iod;
} CreaseRepair;

/* The report's key of @image: "source-neutral", "source-expression", "target-neutral",
 * "result". */
const char *crease_repair_image_key (CreaseRepairImage image);
/* English name for messages: "source neutral", ..., "result". */
const char *crease_repair_image_name (CreaseRepairImage image);

/* The least inter-ocular distance Crease works with, in pixels (doc/algorithm.md §1). */
#define CREASE_MIN_IOD 10.0
/* How far apart a closed contour's upper and lower points are held, times IOD. */
#define CREASE_CLOSED_GAP 0.01

/* The refusals of doc/algorithm.md §1, on the landmarks of one @width x @height image:
 * a coordinate that is not finite, a landmark outside the image, IOD < CREASE_MIN_IOD,
 * a face whose left and right are swapped (mirrored, or a part whose points run the
 * wrong way). Fails with CREASE_ERROR_LANDMARKS naming @image and the landmarks. */
gboolean crease_landmarks_refuse (const CreaseLandmarks *landmarks, int width, int height,
                                  CreaseRepairImage image, GError **error);

/* Checks @landmarks as crease_landmarks_refuse() does, then repairs them in place: the
 * closed contours (inner lip, each eye's lids) whose upper and lower points cross or
 * coincide are put on their common midline, CREASE_CLOSED_GAP * IOD apart; other
 * coincident points are separated along their contour. Appends one CreaseRepair per
 * changed part to @repairs (a GArray of CreaseRepair; may be NULL). Repairing a
 * repaired set changes nothing. */
gboolean crease_landmarks_repair (CreaseLandmarks *landmarks, int width, int height,
                                  CreaseRepairImage image, GArray *repairs, GError **error);

/* For landmarks that another repair (a mesh's unfolding) moved after
 * crease_landmarks_repair(): moves them so that it would leave them alone, and returns
 * TRUE when it moved any. Points closer than its coincidence limit go apart along the
 * line through them, to twice the limit (not along their contours, which may be the
 * way the unfolding came from); else the repairs of crease_landmarks_repair() alone. */
gboolean crease_landmarks_spread (CreaseLandmarks *landmarks);

/* doc/algorithm.md §2: a transferred set @te (V_te) whose closed contours' pairs (inner
 * lip, each eye's lids) come nearer across their axis than the same pair of @tn, or than
 * CREASE_CLOSED_GAP * IOD of @tn where that is less, has each such pair moved apart
 * across the axis, about its midpoint, to that distance. A motion cannot close a closed
 * mouth further than closed. Leaves a @te equal to @tn as it is. */
void crease_landmarks_hold_closed (CreaseLandmarks *te, const CreaseLandmarks *tn);

/* doc/algorithm.md §2 step 8: how far the inner lip of a transferred set @te lies inside
 * its outer lip, as the least over the inner-lip points (the upper points 60-64 from the
 * outer upper lip, the lower points 64-67, 60 from the outer lower lip) of the share of
 * the outer lip's thickness across the axis 48 -> 54, less the share required there:
 * 0.05, or @tn's own where that is less. Negative when an inner-lip point of @te presses
 * onto or past the outer lip (-1 past its ends); G_MAXDOUBLE without an inner lip. */
double crease_landmarks_lip_clearance (const CreaseLandmarks *te, const CreaseLandmarks *tn);

/* Appends to @repairs one record of @image per part for the landmarks that differ
 * between @before and @after (the same size), with their largest displacement, in
 * pixels and in @iod. Returns the largest displacement over all. */
double crease_repairs_add_moved (GArray *repairs, CreaseRepairImage image,
                                 const CreaseLandmarks *before,
                                 const CreaseLandmarks *after, double iod);

/* "target-neutral inner lip 61,67 (2.1 px)" for one repair; (transfer full). */
char *crease_repair_describe (const CreaseRepair *repair);
/* One line for a terminal: "repaired: " and each repair, "; " between them, or
 * "no repairs". (transfer full) */
char *crease_repairs_summary (const GArray *repairs);

G_END_DECLS
