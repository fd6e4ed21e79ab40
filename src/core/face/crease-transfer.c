/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §2: part-by-part landmark motion transfer (paper eq. 1) with head-motion
 * registration. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <math.h>
#include <string.h>

#include "crease-error.h"
#include "crease-repair.h"
#include "crease-transfer.h"

const int crease_stable_points[8] = { 27, 28, 29, 30, 36, 39, 42, 45 };

/* doc/algorithm.md §2.5: parts narrower or lower than this fraction of the IOD fall back. */
#define DEGENERATE_FRACTION 0.05

CreasePoint
crease_affine_apply (const CreaseAffine *a, CreasePoint p)
{
  CreasePoint q;

  q.x = a->m[0] * p.x + a->m[1] * p.y + a->m[2];
  q.y = a->m[3] * p.x + a->m[4] * p.y + a->m[5];
  return q;
}

gboolean
crease_affine_invert (const CreaseAffine *a, CreaseAffine *inverse)
{
  double det = a->m[0] * a->m[4] - a->m[1] * a->m[3];
  double scale = fabs (a->m[0]) + fabs (a->m[1]) + fabs (a->m[3]) + fabs (a->m[4]);
  CreaseAffine inv;

  if (!isfinite (det) || fabs (det) <= 1e-14 * scale * scale)
    return FALSE;
  inv.m[0] = a->m[4] / det;
  inv.m[1] = -a->m[1] / det;
  inv.m[3] = -a->m[3] / det;
  inv.m[4] = a->m[0] / det;
  inv.m[2] = -(inv.m[0] * a->m[2] + inv.m[1] * a->m[5]);
  inv.m[5] = -(inv.m[3] * a->m[2] + inv.m[4] * a->m[5]);
  *inverse = inv;
  return TRUE;
}

/* Closed form, in complex numbers: with p, q the centred moving and fixed points, the
 * map z -> c z + t minimising sum |c p + t - q|^2 has c = sum conj(p) q / sum |p|^2.
 * Coincident moving points leave only the translation. */
CreaseAffine
crease_similarity_fit (const CreaseLandmarks *moving, const CreaseLandmarks *fixed,
                       const int *indices, int n)
{
  CreaseAffine a = { { 1, 0, 0, 0, 1, 0 } };
  CreasePoint pm, pf;
  double num_re = 0.0, num_im = 0.0, den = 0.0, cr = 1.0, ci = 0.0;

  g_return_val_if_fail (moving != NULL && fixed != NULL && indices != NULL && n > 0, a);

  pm = crease_landmarks_centroid (moving, indices, n);
  pf = crease_landmarks_centroid (fixed, indices, n);
  for (int k = 0; k < n; k++)
    {
      double px = moving->points[indices[k]].x - pm.x;
      double py = moving->points[indices[k]].y - pm.y;
      double qx = fixed->points[indices[k]].x - pf.x;
      double qy = fixed->points[indices[k]].y - pf.y;

      num_re += px * qx + py * qy;
      num_im += px * qy - py * qx;
      den += px * px + py * py;
    }
  if (den > 0.0)
    {
      cr = num_re / den;
      ci = num_im / den;
    }
  a.m[0] = cr;
  a.m[1] = -ci;
  a.m[3] = ci;
  a.m[4] = cr;
  a.m[2] = pf.x - (cr * pm.x - ci * pm.y);
  a.m[5] = pf.y - (ci * pm.x + cr * pm.y);
  return a;
}

static void
eye_centres (const CreaseLandmarks *landmarks, CreasePoint *right, CreasePoint *left)
{
  static const int r[] = { 36, 37, 38, 39, 40, 41 };
  static const int l[] = { 42, 43, 44, 45, 46, 47 };

  *right = crease_landmarks_centroid (landmarks, r, 6);
  *left = crease_landmarks_centroid (landmarks, l, 6);
}

/* p -> R(-θ) (p - nose), θ the angle of e_l - e_r. */
CreaseAffine
crease_unified_frame (const CreaseLandmarks *landmarks)
{
  CreaseAffine a = { { 1, 0, 0, 0, 1, 0 } };
  CreasePoint er, el, nose;
  double dx, dy, len, c = 1.0, s = 0.0;

  g_return_val_if_fail (landmarks != NULL, a);

  eye_centres (landmarks, &er, &el);
  nose = landmarks->points[30];
  dx = el.x - er.x;
  dy = el.y - er.y;
  len = hypot (dx, dy);
  if (len > 0.0)
    {
      c = dx / len;
      s = dy / len;
    }
  a.m[0] = c;
  a.m[1] = s;
  a.m[2] = -(c * nose.x + s * nose.y);
  a.m[3] = -s;
  a.m[4] = c;
  a.m[5] = -(-s * nose.x + c * nose.y);
  return a;
}

/* p -> a (b (p)) */
static CreaseAffine
compose (const CreaseAffine *a, const CreaseAffine *b)
{
  CreaseAffine c;

  c.m[0] = a->m[0] * b->m[0] + a->m[1] * b->m[3];
  c.m[1] = a->m[0] * b->m[1] + a->m[1] * b->m[4];
  c.m[2] = a->m[0] * b->m[2] + a->m[1] * b->m[5] + a->m[2];
  c.m[3] = a->m[3] * b->m[0] + a->m[4] * b->m[3];
  c.m[4] = a->m[3] * b->m[1] + a->m[4] * b->m[4];
  c.m[5] = a->m[3] * b->m[2] + a->m[4] * b->m[5] + a->m[5];
  return c;
}

static CreaseLandmarks *
apply_to_all (const CreaseAffine *a, const CreaseLandmarks *landmarks)
{
  CreaseLandmarks *out = crease_landmarks_copy (landmarks);

  for (int i = 0; i < out->n; i++)
    out->points[i] = crease_affine_apply (a, landmarks->points[i]);
  return out;
}

static void
extents (const CreaseLandmarks *landmarks, const int *indices, int n, double *w, double *h)
{
  double x0 = G_MAXDOUBLE, x1 = -G_MAXDOUBLE, y0 = G_MAXDOUBLE, y1 = -G_MAXDOUBLE;

  for (int k = 0; k < n; k++)
    {
      CreasePoint p = landmarks->points[indices[k]];

      x0 = MIN (x0, p.x);
      x1 = MAX (x1, p.x);
      y0 = MIN (y0, p.y);
      y1 = MAX (y1, p.y);
    }
  *w = x1 - x0;
  *h = y1 - y0;
}

/* The per-part scale of eq. 1 along x and y, with the fallbacks of doc/algorithm.md §2.5. */
typedef struct {
  double r[2];                 /* W_tn / W_sn, H_tn / H_sn */
  gboolean degenerate[2];
  double extent_sn[2], extent_tn[2];
} PartScale;

static PartScale
part_scale (CreasePart part, const CreaseLandmarks *sn, const CreaseLandmarks *tn,
            double min_sn, double min_tn)
{
  int idx[CREASE_N_FULL];
  int n = crease_part_indices (part, sn->n, idx);
  PartScale s;

  extents (sn, idx, n, &s.extent_sn[0], &s.extent_sn[1]);
  extents (tn, idx, n, &s.extent_tn[0], &s.extent_tn[1]);
  for (int a = 0; a < 2; a++)
    {
      s.degenerate[a] = !(s.extent_sn[a] >= min_sn) || !(s.extent_tn[a] >= min_tn);
      s.r[a] = s.degenerate[a] ? 0.0 : s.extent_tn[a] / s.extent_sn[a];
    }
  return s;
}

/* doc/algorithm.md §2.5 (revised): an axis of a part whose box is too narrow or too flat
 * in either neutral takes that axis's ratio of the enclosing part (lip -> mouth) when
 * that one is well measured, else the face ratio IOD_tn / IOD_sn. (Checking sn alone
 * let a closed target mouth, H_tn ~ 0, flatten every transferred smile.) */
static void
fallback (PartScale *scale, CreasePart part, const PartScale *enclosing, double iod_ratio,
          double min_sn, GPtrArray *warnings)
{
  static const char *const axis_name[2] = { "width", "height" };
  static const char *const too[2] = { "narrow", "flat" };

  for (int a = 0; a < 2; a++)
    {
      gboolean use_enclosing, in_sn;

      if (!scale->degenerate[a])
        continue;
      use_enclosing = enclosing != NULL && !enclosing->degenerate[a];
      scale->r[a] = use_enclosing ? enclosing->r[a] : iod_ratio;
      in_sn = !(scale->extent_sn[a] >= min_sn);
      crease_warn (warnings,
                   "The %s of the %s face is too %s to measure (%s %.4g px, under "
                   "%.0f%% of the eye distance): its %s is scaled like the %s",
                   crease_part_name (part), in_sn ? "source neutral" : "target neutral",
                   too[a], axis_name[a],
                   in_sn ? scale->extent_sn[a] : scale->extent_tn[a],
                   100 * DEGENERATE_FRACTION, axis_name[a],
                   use_enclosing ? crease_part_name (CREASE_PART_MOUTH) : "whole face");
    }
}

/* Fails unless every point is finite and the eye centres and the stable points are
 * apart, the frame and the head registration being undefined otherwise. */
static gboolean
usable (const CreaseLandmarks *landmarks, const char *what, GError **error)
{
  double spread = 0.0;
  CreasePoint c;

  for (int i = 0; i < landmarks->n; i++)
    if (!isfinite (landmarks->points[i].x) || !isfinite (landmarks->points[i].y))
      {
        g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                     _("Landmark %d of the %s face is not a finite position: place it again"),
                     i, what);
        return FALSE;
      }
  if (!(crease_landmarks_iod (landmarks) > 0.0))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                   _("The eyes of the %s face coincide (landmarks 36-41 and 42-47 have the "
                   "same centre): place the eye landmarks again"), what);
      return FALSE;
    }
  c = crease_landmarks_centroid (landmarks, crease_stable_points, 8);
  for (int k = 0; k < 8; k++)
    spread += fabs (landmarks->points[crease_stable_points[k]].x - c.x) +
              fabs (landmarks->points[crease_stable_points[k]].y - c.y);
  if (!(spread > 0.0))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                   _("The stable landmarks (27-30, 36, 39, 42, 45: nose bridge and eye "
                   "corners) of the %s face coincide: place them again"), what);
      return FALSE;
    }
  return TRUE;
}

gboolean
crease_transfer_frames (const CreaseLandmarks *sn, const CreaseLandmarks *se,
                        const CreaseLandmarks *tn, CreaseTransferFrames *frames,
                        GError **error)
{
  CreaseAffine head, frame_s, se_to_frame;

  g_return_val_if_fail (sn != NULL && se != NULL && tn != NULL && frames != NULL, FALSE);
  g_return_val_if_fail (error == NULL || *error == NULL, FALSE);

  memset (frames, 0, sizeof *frames);
  if (sn->n != se->n || sn->n != tn->n)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                   _("The landmark sets differ in size (source neutral %d, source "
                   "expression %d, target neutral %d): give all three the same scheme"),
                   sn->n, se->n, tn->n);
      return FALSE;
    }
  if (!usable (sn, "source neutral", error) || !usable (se, "source expression", error) ||
      !usable (tn, "target neutral", error))
    return FALSE;

  /* doc/algorithm.md §2.2-2.3: se is registered onto sn, then both go to the frame of sn. */
  head = crease_similarity_fit (se, sn, crease_stable_points,
                                G_N_ELEMENTS (crease_stable_points));
  frame_s = crease_unified_frame (sn);
  frames->frame_t = crease_unified_frame (tn);
  se_to_frame = compose (&frame_s, &head);
  frames->sn = apply_to_all (&frame_s, sn);
  frames->se = apply_to_all (&se_to_frame, se);
  frames->tn = apply_to_all (&frames->frame_t, tn);
  if (!crease_affine_invert (&frames->frame_t, &frames->back))
    g_assert_not_reached ();   /* a rotation and a translation */
  return TRUE;
}

void
crease_transfer_frames_clear (CreaseTransferFrames *frames)
{
  g_clear_pointer (&frames->sn, crease_landmarks_free);
  g_clear_pointer (&frames->se, crease_landmarks_free);
  g_clear_pointer (&frames->tn, crease_landmarks_free);
}

/* doc/algorithm.md §2.4-2.5: every part's ratios, from the neutrals in their frames. The
 * mouth is computed before the lip, which falls back to it. */
static void
part_scales (const CreaseLandmarks *sn, const CreaseLandmarks *tn,
             const CreaseTransferFrames *frames, PartScale *scale, GPtrArray *warnings)
{
  double iod_sn = crease_landmarks_iod (sn);
  double iod_ratio = crease_landmarks_iod (tn) / iod_sn;

  for (int p = 0; p < CREASE_N_PARTS; p++)
    scale[p] = part_scale (p, frames->sn, frames->tn, DEGENERATE_FRACTION * iod_sn,
                           DEGENERATE_FRACTION * crease_landmarks_iod (tn));
  for (int p = 0; p < CREASE_N_PARTS; p++)
    fallback (&scale[p], p, p == CREASE_PART_LIP ? &scale[CREASE_PART_MOUTH] : NULL,
              iod_ratio, DEGENERATE_FRACTION * iod_sn, warnings);
}

/* doc/algorithm.md §2.4, §2.6: the points of part @p of V_te, by eq. 1 or by the motion
 * form (@motion: the motion se - sn in sn's frame, scaled by the part's ratios, turned
 * into F_tn's image by the back map's rotation alone and added to V_tn as given, so that
 * no motion leaves V_tn to the bit). */
static void
place_part (CreaseLandmarks *te, const CreaseLandmarks *tn, const CreaseTransferFrames *frames,
            CreasePart p, const PartScale *scale, gboolean motion)
{
  int idx[CREASE_N_FULL];
  int n = crease_part_indices (p, tn->n, idx);
  CreasePoint cp_sn = crease_landmarks_centroid (frames->sn, idx, n);
  CreasePoint cp_tn = crease_landmarks_centroid (frames->tn, idx, n);
  const double *m = frames->back.m;

  for (int k = 0; k < n; k++)
    {
      int i = idx[k];
      CreasePoint v = frames->se->points[i], q;

      if (motion)
        {
          double dx = (v.x - frames->sn->points[i].x) * scale->r[0];
          double dy = (v.y - frames->sn->points[i].y) * scale->r[1];

          te->points[i].x = tn->points[i].x + (m[0] * dx + m[1] * dy);
          te->points[i].y = tn->points[i].y + (m[3] * dx + m[4] * dy);
          continue;
        }
      q.x = cp_tn.x + (v.x - cp_sn.x) * scale->r[0];
      q.y = cp_tn.y + (v.y - cp_sn.y) * scale->r[1];
      te->points[i] = crease_affine_apply (&frames->back, q);
    }
}

/* doc/algorithm.md §2 step 8: where the inner lip's own ratios press it onto or out of
 * the outer lip of V_te, the inner lip takes the mouth's ratios, as one part with the
 * outer lip, if that leaves it further inside. (A closed mouth's inner-lip box measures
 * the bend of the line between the lips, not the lips: 140's flat mouth with a bent
 * line moved the inner corners of a smile up twice as far as the outer ones.) */
static void
keep_lip_inside (CreaseLandmarks *te, const CreaseLandmarks *tn,
                 const CreaseTransferFrames *frames, const PartScale *scale, gboolean motion,
                 GPtrArray *warnings)
{
  double clear = crease_landmarks_lip_clearance (te, tn);
  g_autoptr (CreaseLandmarks) again = NULL;
  PartScale lip = scale[CREASE_PART_MOUTH];

  if (clear >= 0)
    return;
  again = crease_landmarks_copy (te);
  place_part (again, tn, frames, CREASE_PART_LIP, &lip, motion);
  crease_landmarks_hold_closed (again, tn);
  if (!(crease_landmarks_lip_clearance (again, tn) > clear))
    return;
  memcpy (te->points, again->points, sizeof te->points[0] * te->n);
  crease_warn (warnings,
               _("The inner lip, moved by its own ratios (width %.3g, height %.3g), would "
                 "press onto the outer lip: it is moved like the mouth (%.3g, %.3g)"),
               scale[CREASE_PART_LIP].r[0], scale[CREASE_PART_LIP].r[1], lip.r[0], lip.r[1]);
}

/* doc/algorithm.md §2.4, §2.6: each part placed by its ratios, as eq. 1 writes it or
 * (@motion) in the motion form. */
static CreaseLandmarks *
transfer (const CreaseLandmarks *sn, const CreaseLandmarks *se, const CreaseLandmarks *tn,
          gboolean motion, GPtrArray *warnings, GError **error)
{
  g_auto (CreaseTransferFrames) frames = { 0 };
  PartScale scale[CREASE_N_PARTS];
  CreaseLandmarks *te;

  if (!crease_transfer_frames (sn, se, tn, &frames, error))
    return NULL;
  part_scales (sn, tn, &frames, scale, warnings);
  te = motion ? crease_landmarks_copy (tn) : crease_landmarks_new (sn->n);
  for (int p = 0; p < CREASE_N_PARTS; p++)
    place_part (te, tn, &frames, p, &scale[p], motion);
  crease_landmarks_hold_closed (te, tn);
  keep_lip_inside (te, tn, &frames, scale, motion, warnings);
  return te;
}

CreaseLandmarks *
crease_transfer (const CreaseLandmarks *sn, const CreaseLandmarks *se,
                 const CreaseLandmarks *tn, GPtrArray *warnings, GError **error)
{
  return transfer (sn, se, tn, FALSE, warnings, error);
}

/* doc/algorithm.md §2.4 (the motion form): the motion se - sn in sn's frame, scaled by the
 * part's ratios, turned into F_tn's image by the back map's rotation alone and added to
 * V_tn as given, so that no motion leaves V_tn to the bit. */
CreaseLandmarks *
crease_transfer_motion (const CreaseLandmarks *sn, const CreaseLandmarks *se,
                        const CreaseLandmarks *tn, GPtrArray *warnings, GError **error)
{
  return transfer (sn, se, tn, TRUE, warnings, error);
}
