/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Landmark point sets (iBUG 68, optionally + 11 forehead), their parts, .pts I/O. */
#pragma once

#include <glib.h>

G_BEGIN_DECLS

#define CREASE_N_IBUG 68
#define CREASE_N_FOREHEAD 11
#define CREASE_N_FULL (CREASE_N_IBUG + CREASE_N_FOREHEAD)   /* the paper's 79 */

/* Image pixel coordinates, 0-based: x right, y down, pixel (x, y) centred at (x, y). */
typedef struct {
  double x;
  double y;
} CreasePoint;

typedef struct {
  int n;                 /* CREASE_N_IBUG or CREASE_N_FULL */
  CreasePoint *points;
  /* NULL, or @n flags: TRUE where the user placed the point by hand in the editor, which
   * the repairs of doc/algorithm.md §1 and §3 leave where it is. */
  gboolean *hand;
} CreaseLandmarks;

/* The parts Γ of doc/algorithm.md §1, in this order. */
typedef enum {
  CREASE_PART_PROFILE,     /* 0-16, + 68-78 when present */
  CREASE_PART_RIGHT_BROW,  /* 17-21 (the subject's right) */
  CREASE_PART_LEFT_BROW,   /* 22-26 */
  CREASE_PART_NOSE,        /* 27-35 */
  CREASE_PART_RIGHT_EYE,   /* 36-41 */
  CREASE_PART_LEFT_EYE,    /* 42-47 */
  CREASE_PART_MOUTH,       /* 48-59, outer lip */
  CREASE_PART_LIP,         /* 60-67, inner lip */
  CREASE_N_PARTS
} CreasePart;

/* Returns (transfer full) @n points at (0, 0); @n must be CREASE_N_IBUG or CREASE_N_FULL. */
CreaseLandmarks *crease_landmarks_new (int n);
CreaseLandmarks *crease_landmarks_copy (const CreaseLandmarks *landmarks);
void crease_landmarks_free (CreaseLandmarks *landmarks);
/* Equal points and equal hand marks. */
gboolean crease_landmarks_equal (const CreaseLandmarks *a, const CreaseLandmarks *b);

/* Whether point @index was placed by hand. */
gboolean crease_landmarks_is_hand (const CreaseLandmarks *landmarks, int index);
/* Marks point @index as placed by hand or not; no mark left frees the mask. */
void crease_landmarks_set_hand (CreaseLandmarks *landmarks, int index, gboolean hand);
/* Whether any point is placed by hand. */
gboolean crease_landmarks_any_hand (const CreaseLandmarks *landmarks);
/* Drops every mark. */
void crease_landmarks_clear_hand (CreaseLandmarks *landmarks);

/* Reads an iBUG .pts file (`version: 1`, `n_points: N`, `{`, N lines `x y`, `}`); its
 * coordinates are 1-based and 1 is subtracted. N must be 68 or 79. Fails with
 * CREASE_ERROR_IO or CREASE_ERROR_LANDMARKS naming @path and the line (wrong count,
 * junk, NaN/inf). Returns (transfer full) or NULL. */
CreaseLandmarks *crease_landmarks_load (const char *path, GError **error);
/* The same reading of @len bytes of @data already in memory; @name is used in messages. */
CreaseLandmarks *crease_landmarks_parse (const char *data, gsize len, const char *name,
                                         GError **error);
/* The .pts text crease_landmarks_save() writes. Returns (transfer full). */
GBytes *crease_landmarks_to_bytes (const CreaseLandmarks *landmarks);
/* Writes .pts with 1 added to every coordinate; atomic. */
gboolean crease_landmarks_save (const CreaseLandmarks *landmarks, const char *path,
                                GError **error);
/* Fails with CREASE_ERROR_LANDMARKS naming @what (e.g. "source neutral") and the first
 * landmark index that lies outside [0, width-1] x [0, height-1] or is not finite. */
gboolean crease_landmarks_check (const CreaseLandmarks *landmarks, int width, int height,
                                 const char *what, GError **error);

/* The part a landmark index belongs to (68..78 -> PROFILE). */
CreasePart crease_part_of (int index);
/* English name of a part, e.g. "right brow" (not translated here; the GUI wraps it). */
const char *crease_part_name (CreasePart part);
/* Fills @indices (room for CREASE_N_FULL) with the landmark indices of @part in a set of
 * @n_points points; returns how many. */
int crease_part_indices (CreasePart part, int n_points, int *indices);
/* The index of the left/right mirror partner of @index (itself on the midline). */
int crease_landmark_mirror (int index);

/* The mean 68-point face shape in a normalised frame: right-eye centre (mean 36..41) at
 * (-0.5, 0), left-eye centre at (0.5, 0), y down. Static storage. */
const CreasePoint *crease_mean_shape (void);
/* The landmark (0..67) of @landmarks farthest from the mean shape once the similarity that
 * best fits all 68 points onto it is applied; @offset gets that distance, in eye distances. */
int crease_landmarks_most_misplaced (const CreaseLandmarks *landmarks, double *offset);
/* Places the mean shape by the affine map that sends its right-eye centre, left-eye
 * centre and mouth centre (mean 48..59) to the three given image points (the editor's
 * three-click placement). Returns (transfer full) 68 points. */
CreaseLandmarks *crease_landmarks_from_three_points (CreasePoint right_eye,
                                                     CreasePoint left_eye,
                                                     CreasePoint mouth);

/* iBUG indices of the parts whose centroid is often wanted: each eye, the brows, the
 * outer lip. */
extern const int crease_ibug_right_eye[6];   /* 36..41 */
extern const int crease_ibug_left_eye[6];    /* 42..47 */
extern const int crease_ibug_brows[10];      /* 17..26 */
extern const int crease_ibug_outer_lip[12];  /* 48..59 */

/* The four lip arcs, each from corner to corner in the landmarks' order (the lower ones
 * run back from 54 or 64 to 48 or 60). */
extern const int crease_ibug_outer_upper_lip[7];   /* 48..54 */
extern const int crease_ibug_outer_lower_lip[7];   /* 54..59, 48 */
extern const int crease_ibug_inner_upper_lip[5];   /* 60..64 */
extern const int crease_ibug_inner_lower_lip[5];   /* 64..67, 60 */

/* Centroid of a set of landmark indices. */
CreasePoint crease_landmarks_centroid (const CreaseLandmarks *landmarks, const int *indices,
                                       int n);
/* Inter-ocular distance: |mean(42..47) - mean(36..41)|. */
double crease_landmarks_iod (const CreaseLandmarks *landmarks);
/* How much more of a smile or an opened mouth @expression shows than @neutral, two
 * photos of one person: the gain in mouth width (48-54), mouth opening (62-66) and
 * corner lift (the corners above the lips' centre), each over the photo's inter-ocular
 * distance, summed. Positive when the roles are right, negative when the two look
 * swapped, about 0 when the mouths tell nothing (a frown or a pout lowers it too). */
double crease_landmarks_expression_gain (const CreaseLandmarks *neutral,
                                         const CreaseLandmarks *expression);
/* The box of @n points: *@x0, *@y0 their least x and y, *@x1, *@y1 their largest. No
 * points give the empty box (+inf, +inf, -inf, -inf). */
void crease_points_bounds (const CreasePoint *points, int n, double *x0, double *y0,
                           double *x1, double *y1);
/* Whether (x, y) lies inside the closed polygon @poly of @n points (even-odd rule). */
gboolean crease_point_in_polygon (const CreasePoint *poly, int n, double x, double y);
typedef void (*CreasePixelFunc) (int x, int y, gpointer data);
/* Calls @func (x, y, @data), row by row, for each whole pixel (x, y) with x0 <= x < x1 and
 * y0 <= y < y1 that lies inside polygon @in (@n_in points, crease_point_in_polygon()) and,
 * when @out is not NULL, outside polygon @out (@n_out points). */
void crease_polygon_foreach (const CreasePoint *in, int n_in, const CreasePoint *out, int n_out,
                             int x0, int y0, int x1, int y1, CreasePixelFunc func,
                             gpointer data);

G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseLandmarks, crease_landmarks_free)

/* The file beside the photo @image_path that belongs to it: the photo's name with its
 * extension replaced by @suffix, "a/136.jpg" + ".pts" -> "a/136.pts", + ".labels.png" ->
 * "a/136.labels.png". The extension runs from the last '.' of the base name; a base name
 * with no '.', or whose only '.' starts it (".face"), keeps its whole name. The one rule
 * for "beside" of the CLI (synth, detect) and the editor. Returns (transfer full). */
char *crease_path_beside (const char *image_path, const char *suffix);

G_END_DECLS
