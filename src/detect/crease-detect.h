/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Automatic landmarks: dlib's HOG face detector and 68-point shape predictor, behind C. */
#pragma once

#include "crease-image.h"
#include "crease-landmarks.h"

G_BEGIN_DECLS

/* A loaded face detector and shape predictor. The model is about 100 MB and takes a
 * second or more to read: load it once and reuse it. Detection on one detector is
 * serialised by an internal lock, so one detector may be shared between threads. */
typedef struct _CreaseDetector CreaseDetector;

/* Loads the 68-point shape predictor from @model_path, or from CREASE_DLIB_MODEL (the
 * path libdlib-data installs) when NULL. A missing file fails with
 * CREASE_ERROR_UNSUPPORTED saying to install libdlib-data; a corrupt one with
 * CREASE_ERROR_FORMAT. Returns (transfer full) or NULL. */
CreaseDetector *crease_detector_new (const char *model_path, GError **error);
void crease_detector_free (CreaseDetector *detector);

/* The process-wide detector on the default model, loaded on first use and kept until
 * exit (transfer none). Thread-safe. A failure is not cached: the next call retries. */
CreaseDetector *crease_detector_get_default (GError **error);

/* Detects the faces of @rgb (3 channels, values in [0, 255]) and returns (transfer full)
 * the 68 landmarks of the largest, in @rgb's pixel coordinates, with the 11 forehead
 * points of crease_landmarks_add_forehead() appended when @forehead (79 points).
 * @n_faces (nullable) receives the number of faces found. The face box is searched on a
 * copy downscaled to about CREASE_DETECT_SIZE pixels on its longer side (then, if no
 * face is found, at successively finer scales, and twice the full size for images of up
 * to 1 megapixel), and the shape predictor runs at full resolution. dlib gives whole
 * pixels; points it puts outside the image (a cut-off chin) are clamped onto the border,
 * so that the result passes crease_landmarks_check(). No face fails with
 * CREASE_ERROR_LANDMARKS. */
CreaseLandmarks *crease_detector_detect (CreaseDetector *detector, const CreaseImage *rgb,
                                         gboolean forehead, int *n_faces, GError **error);

/* Longer side, in pixels, of the copy on which faces are first searched. dlib's detector
 * finds faces down to about 80 pixels wide at that scale. */
#define CREASE_DETECT_SIZE 480

/* Timings of one detection, in milliseconds, for `crease-cli detect --bench`. */
typedef struct {
  double convert_ms;   /* float RGB -> 8-bit grey and the downscaled copy */
  double faces_ms;     /* the HOG face search */
  double shape_ms;     /* the shape predictor at full resolution */
  double total_ms;
} CreaseDetectTimings;

/* As crease_detector_detect(), also filling @timings (nullable). */
CreaseLandmarks *crease_detector_detect_timed (CreaseDetector *detector,
                                               const CreaseImage *rgb, gboolean forehead,
                                               int *n_faces, CreaseDetectTimings *timings,
                                               GError **error);

/* Returns (transfer full) a 79-point copy of the 68 points of @landmarks with the 11
 * forehead points (doc/algorithm.md §1, indices 68..78) estimated from the brows and the face
 * height, each clamped into the @width x @height image. When @landmarks has 79 points
 * already, its forehead points are replaced.
 *
 * "Left temple to right temple" does not say whose left: we take the subject's, as
 * doc/algorithm.md §1 does for the brows. Index 68 is the subject's left temple (the
 * image's right in a frontal photo, beside point 16), 78 the subject's right (beside
 * point 0), so that 0..16 followed by 68..78 runs once around the face as one closed
 * outline.
 *
 * In the frame of the eye line (u from the right eye centre to the left, v = u turned a
 * quarter towards the chin), with C at the middle of the outer brow ends 17 and 26 along
 * u and at the mean of the brows (17..26) along v, A half the distance of 17 and 26
 * along u, and H the distance along v from C to the chin (8), point 68 + k is
 * C + X_k A u + Y_k H v, where (X_k, Y_k) are the mirror-averaged
 * mean positions of the hairline points (134..144) of the 16 hand-placed FRL templates
 * of the London set, in that frame. */
CreaseLandmarks *crease_landmarks_add_forehead (const CreaseLandmarks *landmarks, int width,
                                                int height);

G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseDetector, crease_detector_free)

G_END_DECLS
