/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §1: the inner lip of a closed mouth put on the photo's line between
 * the lips when the detector drew it open, an outer lip drawn round a beard or a
 * moustache put back on the lip's edge, and an expression's upper lip drawn far thicker
 * than its neutral's held to the neutral's thickness. */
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

/* An expression's outer upper lip (49-53) drawn far thicker than its neutral's: a smile
 * stretches the upper lip, and over the London set it comes out 0.63-1.11 times as thick
 * as in the neutral, while a detector that puts the outer lip on pale skin under a
 * moustache makes it twice as thick. When the mean thickness at 50-52 across the axis
 * 60-64 (from the inner lip 60-64, in each photo's IOD) of @expression is more than 1.3
 * times @neutral's and more than 0.02 IOD over it, the five points move across the axis
 * towards the inner lip, each by the share that gives the neutral's thickness; the
 * corners and the inner lip stay. Run it on the refined landmarks of both
 * (crease_lips_refine()). Appends a CreaseRepair of @image to @repairs (may be NULL);
 * returns TRUE when it moved points. */
gboolean crease_lips_hold_upper (const CreaseLandmarks *neutral, CreaseLandmarks *expression,
                                 CreaseRepairImage image, GArray *repairs);

/* Every repair of doc/algorithm.md §1 on one image's landmarks, in their order: the lips
 * refined against @photo (skipped when NULL), for the source expression the upper lip held
 * against @neutral (its repaired landmarks; skipped when NULL), then
 * crease_landmarks_repair() in a @width x @height frame. */
gboolean crease_lips_repair_all (CreaseLandmarks *landmarks, const CreaseImage *photo,
                                 const CreaseLandmarks *neutral, int width, int height,
                                 CreaseRepairImage image, GArray *repairs, GError **error);

G_END_DECLS
