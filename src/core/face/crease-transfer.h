/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §2: landmark motion transfer part by part (paper eq. 1), with head-motion
 * registration. */
#pragma once

#include "crease-landmarks.h"

G_BEGIN_DECLS

/* A 2-D similarity or affine map: x' = m[0] x + m[1] y + m[2], y' = m[3] x + m[4] y + m[5]. */
typedef struct {
  double m[6];
} CreaseAffine;

CreasePoint crease_affine_apply (const CreaseAffine *a, CreasePoint p);
gboolean crease_affine_invert (const CreaseAffine *a, CreaseAffine *inverse);

/* The stable points of doc/algorithm.md §2.2: {27, 28, 29, 30, 36, 39, 42, 45}. */
extern const int crease_stable_points[8];

/* Least-squares similarity (rotation, uniform scale, translation) taking
 * moving[indices] onto fixed[indices]. */
CreaseAffine crease_similarity_fit (const CreaseLandmarks *moving, const CreaseLandmarks *fixed,
                                    const int *indices, int n);
/* The unified frame of doc/algorithm.md §2.1 for @landmarks: rotation making e_r -> e_l
 * horizontal, origin at the nose tip (30), no scaling. Image -> frame. */
CreaseAffine crease_unified_frame (const CreaseLandmarks *landmarks);

/* doc/algorithm.md §2.1-2.3, the steps every geometry shares: the three sets checked
 * (sizes, finite, eyes and stable points apart), se registered onto sn by the stable
 * points' similarity, and sn, se in sn's unified frame, tn in its own. @back maps tn's
 * frame to F_tn's image coordinates. Fails with CREASE_ERROR_LANDMARKS as crease_transfer. */
typedef struct {
  CreaseLandmarks *sn, *se, *tn;
  CreaseAffine frame_t, back;
} CreaseTransferFrames;

gboolean crease_transfer_frames (const CreaseLandmarks *sn, const CreaseLandmarks *se,
                                 const CreaseLandmarks *tn, CreaseTransferFrames *frames,
                                 GError **error);
void crease_transfer_frames_clear (CreaseTransferFrames *frames);
G_DEFINE_AUTO_CLEANUP_CLEAR_FUNC (CreaseTransferFrames, crease_transfer_frames_clear)

/* doc/algorithm.md §2: V_te from V_sn, V_se, V_tn (all of one size n, 68 or 79). Degenerate parts
 * (doc/algorithm.md §2.5) fall back and add a warning to @warnings (nullable). Fails with
 * CREASE_ERROR_LANDMARKS when the sets differ in size or the source eyes coincide.
 * The result's closed contours are held apart (crease_landmarks_hold_closed(), doc/algorithm.md §2 step 7).
 * Returns (transfer full) in F_tn image coordinates. */
CreaseLandmarks *crease_transfer (const CreaseLandmarks *sn, const CreaseLandmarks *se,
                                  const CreaseLandmarks *tn, GPtrArray *warnings,
                                  GError **error);

/* doc/algorithm.md §2.4, the motion form: V_te = V_tn + (V_se - V_sn) · diag(W_tn/W_sn,
 * H_tn/H_sn) per part, the ratios, fallbacks and frames as crease_transfer's. V_sn = V_se
 * gives V_tn exactly. Holds, fails and returns as crease_transfer. */
CreaseLandmarks *crease_transfer_motion (const CreaseLandmarks *sn, const CreaseLandmarks *se,
                                         const CreaseLandmarks *tn, GPtrArray *warnings,
                                         GError **error);

G_END_DECLS
