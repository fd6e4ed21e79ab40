/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §1: the inner lip of a closed mouth put on the photo's line between
 * the lips when the detector drew it open, and an outer lip drawn round a beard or a
 * moustache put back on the lip's edge. */
#pragma once

#include "crease-image.h"
#include "crease-repair.h"

G_BEGIN_DECLS

/* Checks inside the inner lip (60-67) of @landmarks whether the mouth in @image is really
 * open: the median, over the columns from 61 to 63, of the share and of the height of
 * pixels that are not lip (less red than the lips, far darker or brighter than them).
 * When both are small (a closed mouth) and the inner pairs are more than 0.02 IOD apart,
 * each pair 61/67, 62/66, 63/65 goes onto the darkest valley of the photo between them
 * (searched no further than 0.02 IOD outside the pair), CREASE_CLOSED_GAP * IOD apart,
 * moving only across the axis 60-64; the corners stay. Open mouths, and landmarks that
 * are not usable (not finite, IOD under CREASE_MIN_IOD), are left as they are.
 * Then the outer lip, each side (49-53, 55-59) on its own: when at least three of its
 * points lie on hair (less red than the skin 0.04-0.12 IOD beyond them, and less red for
 * its light, unlike a shadow) more than 0.04 IOD from where the hair ends towards the
 * inner lip, and none the other way, the side's points move across the axis 60-64 by
 * their offsets smoothed with their neighbours'; the corners stay. Appends a CreaseRepair
 * of @image per part moved to @repairs (may be NULL); returns TRUE when it moved points.
 * Run it before crease_landmarks_repair(). */
gboolean crease_lips_refine (CreaseLandmarks *landmarks, const CreaseImage *photo,
                             CreaseRepairImage image, GArray *repairs);

G_END_DECLS
