/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The opened mouth filled from the source expression, blended in the gradient domain (private). */
#pragma once

#include "crease-dawf.h"
#include "crease-labels.h"
#include "crease-landmarks.h"

G_BEGIN_DECLS

/* Whether the result opens the mouth: @te's inner-lip polygon 60..67 encloses clearly
 * more than @tn's (by 20 % and by 0.01 IOD²). */
gboolean crease_mouth_opens (const CreaseLandmarks *te, const CreaseLandmarks *tn);

/* The mouth to fill, on the te grid (@width x @height): 1 at the pixels inside @te's
 * opening as the result draws it (crease_lip_inner_ring(), a smooth curve through its
 * inner-lip landmarks, knots from @tn), when the mouth opens (crease_mouth_opens());
 * NULL when it does not (a closed expression, or a target as open as the result): then
 * there is nothing to fill. Returns (transfer full). */
CreaseLabels *crease_mouth_mask (const CreaseLandmarks *te, const CreaseLandmarks *tn,
                                 int width, int height);

/* A photo as the fill's gain reads it: @image (either kind) with @landmarks in the
 * coordinates of its @box (nullable: the image's own). */
typedef struct {
  const CreaseImage *image;
  const CreaseRect *box;
  const CreaseLandmarks *landmarks;
} CreaseMouthPhoto;

/* What the fill's gain reads of a photo, each the light (Y) of a polygon of its
 * landmarks: the white of both eyes (P95 of the lids' polygons 36..41, 42..47), the nose's
 * median (27, 35, 33, 31), the teeth (P90 inside the inner lip 60..67), the lips' median
 * (between the outer lip 48..59 and the inner). */
typedef enum {
  CREASE_MOUTH_WHITE,
  CREASE_MOUTH_NOSE,
  CREASE_MOUTH_TEETH,
  CREASE_MOUTH_LIPS,
} CreaseMouthMeasure;

/* @measure of @photo; -1 under 20 pixels (an eye: either eye). */
double crease_mouth_measure (const CreaseMouthPhoto *photo, CreaseMouthMeasure measure);

/* The landmarks @measure reads: @first to @last. */
void crease_mouth_measure_points (CreaseMouthMeasure measure, int *first, int *last);

/* The measures the gain reads: the white of F_sn's and F_tn's eyes, F_sn's and F_se's
 * noses, F_se's teeth, F_se's and F_tn's lips. */
typedef struct {
  double white_sn, white_tn, nose_sn, nose_se, teeth_se, lips_se, lips_tn;
} CreaseMouthGainFigures;
#define CREASE_MOUTH_GAIN_FIGURES 7   /* its members */

/* The gain crease_mouth_fill() gives F_se's differences (doc/algorithm.md §10, "Light"):
 * with e the white of F_tn's eyes over F_sn's over F_se's exposure against F_sn's (their
 * noses' ratio): the exposure's ratio; the g that puts F_se's teeth at e times their
 * light, given the fill starts from the target's lips: g = (e T - L_tn) / (T - L_se),
 * within 0.4..2.5; 1 where an eye is not seen or the teeth are not 20 grey levels over
 * the lips, going to g by 60 (a smoothstep). Sets @lips to L_tn (NaN when its ring has too
 * few pixels). */
double crease_mouth_fill_gain (const CreaseMouthGainFigures *figures, double *lips);

/* How the fill is lit and coloured on the target: @gain and @lips (crease_mouth_fill_gain()),
 * the share @keep_colour of F_se's colour kept (1 on a colour photo), the rest the target's
 * mean chromaticity @tone (U/Y, V/Y) at the filled light (crease_mouth_target_colour()),
 * and the share @source_colour of colour F_se shows (crease_mouth_source_colour(); 0 on a
 * greyscale photo), what it lacks the chromaticity @white of the target's eyes' white at
 * the filled light. doc/algorithm.md §10, "Colour". */
typedef struct {
  double gain;
  double lips;         /* L_tn: the light the fill starts from inside; NaN: the
                        * median around the mask */
  double keep_colour;
  double tone[2];
  double source_colour;
  double white[2];
} CreaseMouthLight;

/* Sets @light's keep_colour and tone from the chromaticity over @tn's face (the jaw and
 * the brows' polygon): the fill keeps F_se's colour where the photo shows colours (their
 * spread at least 0.045), and takes the photo's one tone where it has one (greyscale or
 * toned, under 0.015), a smoothstep between. Sets its white to the mean chromaticity of
 * the brightest quarter of each eye's lids' polygon. */
void crease_mouth_target_colour (const CreaseMouthPhoto *tn, CreaseMouthLight *light);

/* The share of F_se's colour @se shows, measured as crease_mouth_target_colour() measures
 * the target's: 1 on a colour photo, 0 on a greyscale or toned one. */
double crease_mouth_source_colour (const CreaseMouthPhoto *se);

/* Fills @tn_yuv (the warped target, Y, U, V on the te grid) inside @mask with F_se's
 * inner mouth: each pixel of te's drawn opening is mapped to F_se (@se_rgb, landmarks
 * @se) by the fan of triangles from its centroid to the same curve's edges on both
 * (knots from @tn), and the result
 * solves the Poisson equation whose guidance is F_se's gradients (the 8-neighbour
 * differences of doc/algorithm.md §5 with λ = 1, times @light's gain) and whose boundary is the target's lips around the
 * mask, for Y; U and V keep F_se's chromaticity at that light (@light's share of it), the Poisson colour only in
 * a ring along the lips (0.03 IOD, fading). @solver caches the factorisation between calls (a pointer to
 * NULL at first; free with crease_dawf_solver_free). doc/algorithm.md §10. */
gboolean crease_mouth_fill (const CreaseLabels *mask, const CreaseImage *se_rgb,
                            const CreaseLandmarks *se, const CreaseLandmarks *te,
                            const CreaseLandmarks *tn, const CreaseMouthLight *light,
                            CreaseImage *tn_yuv, CreaseDawfSolver **solver, GError **error);

/* The inner-lip polygon's area (shoelace) of @landmarks, in pixels². */
double crease_mouth_inner_area (const CreaseLandmarks *landmarks);

G_END_DECLS
