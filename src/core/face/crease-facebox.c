/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The face box the pipeline works on, and moving landmarks into it and back. */
#include "config.h"

#include <math.h>

#include "crease-facebox.h"

/* Why a margin of 0.5 s (s = the larger side of the 68 landmarks' box, about the face's
 * width; 500 px on the 1350×1350 London photos):
 * - the deformed area is inside: the box holds V_tn and V_te both, so an opened jaw or a
 *   raised brow is in it before any margin is added;
 * - the mesh has room: its frame vertices are fixed on the box's edge (doc/algorithm.md §3),
 *   so V_te's displacements (at most about 0.1 s for a wide smile or an open mouth) fade to
 *   zero over at least 0.5 s, a strain under 0.2: no fold, no visible squeeze of the neck
 *   or hair;
 * - the wrinkles are inside: forehead wrinkles, the highest, lie within 0.35 s above the
 *   brows; and the painted regions' own box is added to every box anyway (carried to the
 *   other images by their landmarks), so a region painted far out is never cut.
 * A margin of 1 s, as first thought, made the box 3 s wide: all of a 1350×1800 portrait,
 * and 1.8 times more pixels than 0.5 s for nothing the margin needs. */

static void
grow (double *x0, double *y0, double *x1, double *y1, double x, double y)
{
  *x0 = MIN (*x0, x);
  *y0 = MIN (*y0, y);
  *x1 = MAX (*x1, x);
  *y1 = MAX (*y1, y);
}

static int
snap_down (double v)
{
  return (int) floor (v / CREASE_FACE_SNAP) * CREASE_FACE_SNAP;
}

static int
snap_up (double v)
{
  return (int) ceil (v / CREASE_FACE_SNAP) * CREASE_FACE_SNAP;
}

CreaseRect
crease_face_box (const CreaseLandmarks *const *sets, int n_sets, const CreaseRect *extra,
                 int width, int height)
{
  double x0, y0, x1, y1, margin;
  int bx0, by0, bx1, by1;

  g_return_val_if_fail (n_sets > 0 && sets[0] != NULL, ((CreaseRect) { 0, 0, width, height }));

  crease_points_bounds (sets[0]->points, sets[0]->n, &x0, &y0, &x1, &y1);
  margin = CREASE_FACE_MARGIN * MAX (x1 - x0, y1 - y0);
  for (int k = 1; k < n_sets; k++)
    if (sets[k] != NULL)
      for (int i = 0; i < sets[k]->n; i++)
        grow (&x0, &y0, &x1, &y1, sets[k]->points[i].x, sets[k]->points[i].y);
  if (extra != NULL && extra->width > 0 && extra->height > 0)
    {
      grow (&x0, &y0, &x1, &y1, extra->x, extra->y);
      grow (&x0, &y0, &x1, &y1, extra->x + extra->width - 1, extra->y + extra->height - 1);
    }
  /* Clamped in doubles first: far-out values must not overflow the int conversion. */
  bx0 = snap_down (CLAMP (x0 - margin, 0, width));
  by0 = snap_down (CLAMP (y0 - margin, 0, height));
  bx1 = MIN (snap_up (CLAMP (x1 + margin + 1, 0, width)), width);
  by1 = MIN (snap_up (CLAMP (y1 + margin + 1, 0, height)), height);
  bx0 = CLAMP (bx0, 0, MAX (bx1 - 1, 0));
  by0 = CLAMP (by0, 0, MAX (by1 - 1, 0));
  return (CreaseRect) { bx0, by0, MAX (bx1 - bx0, 1), MAX (by1 - by0, 1) };
}

static double
carry (double v, double f0, double f1, double t0, double t1)
{
  return f1 > f0 ? t0 + (v - f0) * (t1 - t0) / (f1 - f0) : v - f0 + t0;
}

CreaseRect
crease_rect_carry (const CreaseRect *box, const CreaseLandmarks *from, const CreaseLandmarks *to)
{
  double fx0, fy0, fx1, fy1, tx0, ty0, tx1, ty1, x0, y0, x1, y1;

  crease_points_bounds (from->points, from->n, &fx0, &fy0, &fx1, &fy1);
  crease_points_bounds (to->points, to->n, &tx0, &ty0, &tx1, &ty1);
  x0 = carry (box->x, fx0, fx1, tx0, tx1);
  x1 = carry (box->x + box->width, fx0, fx1, tx0, tx1);
  y0 = carry (box->y, fy0, fy1, ty0, ty1);
  y1 = carry (box->y + box->height, fy0, fy1, ty0, ty1);
  x0 = CLAMP (floor (x0), -1e6, 1e6);
  y0 = CLAMP (floor (y0), -1e6, 1e6);
  x1 = CLAMP (ceil (x1), -1e6, 1e6);
  y1 = CLAMP (ceil (y1), -1e6, 1e6);
  return (CreaseRect) { (int) x0, (int) y0, (int) (x1 - x0), (int) (y1 - y0) };
}

CreaseLandmarks *
crease_landmarks_to_box (const CreaseLandmarks *landmarks, const CreaseRect *box)
{
  CreaseLandmarks *out = crease_landmarks_copy (landmarks);

  for (int i = 0; i < out->n; i++)
    {
      out->points[i].x -= box->x;
      out->points[i].y -= box->y;
    }
  return out;
}

void
crease_landmarks_from_box (CreaseLandmarks *landmarks, const CreaseRect *box)
{
  for (int i = 0; i < landmarks->n; i++)
    {
      landmarks->points[i].x += box->x;
      landmarks->points[i].y += box->y;
    }
}

CreaseRect
crease_source_box (const CreaseLandmarks *own, const CreaseLandmarks *se,
                   const CreaseRect *labels_bounds, int width, int height)
{
  const CreaseLandmarks *sets[] = { own };
  CreaseRect extra = *labels_bounds;

  if (extra.width > 0)
    extra = crease_rect_carry (labels_bounds, se, own);
  return crease_face_box (sets, 1, &extra, width, height);
}
