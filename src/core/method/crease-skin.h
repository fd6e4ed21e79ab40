/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §5: where the target's range is measured. */
#pragma once

#include "crease-landmarks.h"

G_BEGIN_DECLS

/* Sets @mask (@width x @height) to 1 on the skin of the face of @landmarks (68 or 79), 0
 * elsewhere: inside the profile and the forehead (its points, or the brows raised 0.6 IOD),
 * outside the eyes (grown 1.5 times from their centres), the brows (0.08 IOD either side),
 * the nostrils (0.15 IOD over the nose's base) and the lips (grown 1.1 times). */
void crease_skin_mask (const CreaseLandmarks *landmarks, int width, int height, guint8 *mask);

G_END_DECLS
