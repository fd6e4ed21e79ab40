/* SPDX-License-Identifier: GPL-3.0-or-later */
/* A source sequence run: landmarks tracked, regions carried, one pipeline run per frame. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-error.h"
#include "crease-facebox.h"
#include "crease-parallel.h"
#include "crease-pipeline-private.h"
#include "crease-sequence.h"

/* A pixel is static between two frames when the target moves by less than this there. */
#define STILL_MOTION_PX 0.1

CreaseTrack *
crease_sequence_track (CreaseSequence *s, CreaseSequenceDetectFunc detect, gpointer data,
                       double strength, GCancellable *cancellable, GError **error)
{
  int n = crease_sequence_n_frames (s);
  g_autoptr (GPtrArray) raw = g_ptr_array_new_with_free_func ((GDestroyNotify) crease_landmarks_free);
  CreaseTrack *track;

  for (int t = 0; t < n; t++)
    {
      g_autoptr (CreaseImage) frame = NULL;
      CreaseLandmarks *lm;

      if (g_cancellable_set_error_if_cancelled (cancellable, error))
        return NULL;
      frame = crease_sequence_read (s, t, error);
      if (frame == NULL)
        return NULL;
      lm = detect (frame, t, data, error);
      if (lm == NULL)
        return NULL;
      if (raw->len > 0 && lm->n != ((CreaseLandmarks *) raw->pdata[0])->n)
        {
          g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                       "Frame %d of %s has %d landmarks and frame 1 %d: give every frame "
                       "the same landmarks", t + 1, crease_sequence_name (s), lm->n,
                       ((CreaseLandmarks *) raw->pdata[0])->n);
          crease_landmarks_free (lm);
          return NULL;
        }
      g_ptr_array_add (raw, lm);
    }
  track = crease_track_new ((CreaseLandmarks **) raw->pdata, n);
  crease_track_smooth (track, strength);
  {
    int width, height;

    crease_sequence_size (s, &width, &height);
    crease_sequence_spread_repairs (track, width, height);
  }
  return track;
}

#define SPREAD_FRAMES 3

int
crease_sequence_spread_repairs (CreaseTrack *track, int width, int height)
{
  int n = track->n_frames, points = track->raw[0]->n, repaired = 0;
  g_autofree CreasePoint *d = g_new0 (CreasePoint, (gsize) n * points);

  for (int t = 0; t < n; t++)
    {
      g_autoptr (CreaseLandmarks) copy = crease_landmarks_copy (track->smoothed[t]);
      gboolean moved = FALSE;

      if (!crease_landmarks_repair (copy, width, height, CREASE_REPAIR_SOURCE_EXPRESSION,
                                    NULL, NULL))
        continue;
      for (int j = 0; j < points; j++)
        {
          d[(gsize) t * points + j].x = copy->points[j].x - track->smoothed[t]->points[j].x;
          d[(gsize) t * points + j].y = copy->points[j].y - track->smoothed[t]->points[j].y;
          moved |= d[(gsize) t * points + j].x != 0 || d[(gsize) t * points + j].y != 0;
        }
      repaired += moved;
    }
  for (int t = 0; t < n && repaired > 0; t++)
    for (int j = 0; j < points; j++)
      {
        CreasePoint best = { 0, 0 };
        double size = 0;

        for (int s = MAX (0, t - SPREAD_FRAMES); s <= MIN (n - 1, t + SPREAD_FRAMES); s++)
          {
            const CreasePoint *ds = &d[(gsize) s * points + j];
            double g = exp (-0.5 * (t - s) * (t - s)), m = g * hypot (ds->x, ds->y);

            if (m > size)
              {
                size = m;
                best = (CreasePoint) { g * ds->x, g * ds->y };
              }
          }
        track->smoothed[t]->points[j].x += best.x;
        track->smoothed[t]->points[j].y += best.y;
      }
  return repaired;
}

/* The warp from the frame's box grid (@box) to the key frame's image. */
static CreaseWarpMap *
key_map (const CreaseLandmarks *key, const CreaseLandmarks *frame, const CreaseRect *box,
         GError **error)
{
  g_autoptr (CreaseLandmarks) local = crease_landmarks_to_box (frame, box);
  g_autoptr (CreaseTopology) topology = crease_topology_build (local, box->width,
                                                               box->height, error);

  if (topology == NULL)
    return NULL;
  return crease_warp_map_unfolded (topology, local, "frame", key, "key frame", box->width,
                                   box->height, error);
}

CreaseLabels *
crease_sequence_carry_labels (const CreaseLabels *key_labels, const CreaseLandmarks *key,
                              const CreaseLandmarks *frame, int width, int height,
                              GError **error)
{
  g_autoptr (CreaseWarpMap) map = NULL;
  g_autoptr (CreaseLabels) local = NULL;
  CreaseLabels *out;
  CreaseRect bounds = { 0 }, box;

  if (crease_landmarks_equal (key, frame) && key_labels->width == width
      && key_labels->height == height)
    return crease_labels_copy (key_labels);
  crease_labels_bounds (key_labels, &bounds);
  box = crease_source_box (frame, key, &bounds, width, height);
  map = key_map (key, frame, &box, error);
  if (map == NULL)
    return NULL;
  local = crease_warp_labels (key_labels, map);
  out = crease_labels_new (width, height);
  for (int y = 0; y < box.height; y++)
    memcpy (out->data + (gsize) (box.y + y) * width + box.x, local->data + (gsize) y * box.width,
            box.width);
  return out;
}

static void
clear_timing (gpointer p)
{
  g_free (((CreaseTiming *) p)->stage);
}

static GArray *
timings_new (void)
{
  GArray *a = g_array_new (FALSE, TRUE, sizeof (CreaseTiming));

  g_array_set_clear_func (a, clear_timing);
  return a;
}

/* Adds @r's stage times to @into. */
static void
add_timings (GArray *into, const CreaseResult *r)
{
  for (guint i = 0; i < r->timings->len; i++)
    {
      const CreaseTiming *t = &g_array_index (r->timings, CreaseTiming, i);
      guint k = 0;

      while (k < into->len && strcmp (g_array_index (into, CreaseTiming, k).stage, t->stage))
        k++;
      if (k == into->len)
        {
          CreaseTiming added = { g_strdup (t->stage), 0 };

          g_array_append_val (into, added);
        }
      g_array_index (into, CreaseTiming, k).ms += t->ms;
    }
}

void
crease_sequence_stats_clear (CreaseSequenceStats *st)
{
  g_clear_pointer (&st->cold_stages, g_array_unref);
  g_clear_pointer (&st->warm_stages, g_array_unref);
  g_clear_pointer (&st->frame_flicker, g_free);
  g_clear_pointer (&st->frame_repairs, g_free);
  g_clear_pointer (&st->frame_ms, g_free);
  memset (st, 0, sizeof *st);
}

/* The measures on F_tn's whole frame: per pixel the target's motion, Y, and whether it
 * lies in the regions or the te grid, of the frames t - 2, t - 1 and t. */
typedef struct {
  int width, height;
  float *ux[2], *uy[2], *y[3];
  guint8 *kind[2];      /* 0 outside the te grid, 1 static candidate, 2 region, 3 mouth */
  int seen;
  double flicker_sum, region_sum, smooth_sum;
  gsize flicker_n, region_n, smooth_n;
} Measure;

static void
measure_init (Measure *m, int width, int height)
{
  gsize n = (gsize) width * height;

  memset (m, 0, sizeof *m);
  m->width = width;
  m->height = height;
  for (int k = 0; k < 2; k++)
    {
      m->ux[k] = crease_alloc_floats (n);
      m->uy[k] = crease_alloc_floats (n);
      m->kind[k] = g_malloc0 (n);
    }
  for (int k = 0; k < 3; k++)
    m->y[k] = crease_alloc_floats (n);
}

static void
measure_clear (Measure *m)
{
  for (int k = 0; k < 2; k++)
    {
      g_free (m->ux[k]);
      g_free (m->uy[k]);
      g_free (m->kind[k]);
    }
  for (int k = 0; k < 3; k++)
    g_free (m->y[k]);
}

static void
rotate (gpointer *a, int n)
{
  gpointer first = a[0];

  memmove (a, a + 1, (n - 1) * sizeof (gpointer));
  a[n - 1] = first;
}

/* Frame t's motion and kinds from its run @r and pipeline @p. */
static void
measure_frame_state (Measure *m, CreasePipeline *p, const CreaseResult *r)
{
  const CreaseWarpMap *map = p->aligned ? NULL : p->map[CREASE_ROLE_TN];
  float *ux = m->ux[1], *uy = m->uy[1];
  guint8 *kind = m->kind[1];

  memset (kind, 0, (gsize) m->width * m->height);
  for (int y = 0; y < r->height; y++)
    for (int x = 0; x < r->width; x++)
      {
        gsize i = (gsize) y * r->width + x;
        gsize o = (gsize) (r->frame_y + y) * m->width + r->frame_x + x;
        gboolean covered = map && isfinite (map->sx[i]) && isfinite (map->sy[i]);

        ux[o] = covered ? x - map->sx[i] : 0;
        uy[o] = covered ? y - map->sy[i] : 0;
        kind[o] = r->mouth_mask && r->mouth_mask->data[i] ? 3 : r->labels->data[i] ? 2 : 1;
      }
}

/* Adds frame t (8-bit RGB @rgb of F_tn's frame) to the measures; its flicker, or NAN. */
static double
measure_add (Measure *m, CreasePipeline *p, const CreaseResult *r, const guint8 *rgb)
{
  gsize n = (gsize) m->width * m->height, count = 0;
  double sum = 0;
  float *y;

  rotate ((gpointer *) m->y, 3);
  rotate ((gpointer *) m->ux, 2);
  rotate ((gpointer *) m->uy, 2);
  rotate ((gpointer *) m->kind, 2);
  measure_frame_state (m, p, r);
  y = m->y[2];
  for (gsize i = 0; i < n; i++)
    y[i] = 0.299f * rgb[3 * i] + 0.587f * rgb[3 * i + 1] + 0.114f * rgb[3 * i + 2];
  m->seen++;
  for (gsize i = 0; m->seen >= 2 && i < n; i++)
    {
      int a = m->kind[0][i], b = m->kind[1][i];
      double d;

      if (a == 0 || b == 0 || a == 3 || b == 3
          || hypot (m->ux[1][i] - m->ux[0][i], m->uy[1][i] - m->uy[0][i]) >= STILL_MOTION_PX)
        continue;
      d = fabsf (y[i] - m->y[1][i]);
      if (a == 1 && b == 1)
        {
          sum += d;
          count++;
        }
      else
        {
          m->region_sum += d;
          m->region_n++;
        }
    }
  m->flicker_sum += sum;
  m->flicker_n += count;
  for (gsize i = 0; m->seen >= 3 && i < n; i++)
    if (m->kind[1][i] == 2)
      {
        m->smooth_sum += fabsf (y[i] - 2 * m->y[1][i] + m->y[0][i]);
        m->smooth_n++;
      }
  return count ? sum / count : NAN;
}

/* Frame @t's inputs: the neutral frame as SN, frame t as SE, the carried regions. */
static gboolean
frame_inputs (CreaseSequence *s, const CreaseTrack *track, const CreaseInputs *target,
              const CreaseSequenceFrames *frames, CreaseImage *neutral, int t,
              CreaseInputs *in, GError **error)
{
  int width, height;

  crease_sequence_size (s, &width, &height);
  crease_inputs_init (in);
  in->params = target->params;
  in->image[CREASE_ROLE_SN] = crease_image_ref (neutral);
  in->image[CREASE_ROLE_SE] = t == frames->neutral ? crease_image_ref (neutral)
                                                   : crease_sequence_read (s, t, error);
  in->image[CREASE_ROLE_TN] = crease_image_ref (target->image[CREASE_ROLE_TN]);
  in->landmarks[CREASE_ROLE_SN] = crease_landmarks_copy (track->smoothed[frames->neutral]);
  in->landmarks[CREASE_ROLE_SE] = crease_landmarks_copy (track->smoothed[t]);
  in->landmarks[CREASE_ROLE_TN] = crease_landmarks_copy (target->landmarks[CREASE_ROLE_TN]);
  if (in->image[CREASE_ROLE_SE] == NULL)
    return FALSE;
  in->labels = crease_sequence_carry_labels (target->labels, track->smoothed[frames->key],
                                             track->smoothed[t], width, height, error);
  return in->labels != NULL;
}

/* F_tn's whole frame with the run's te grid @rgb in it, 8-bit RGB, into @frame. */
static void
frame_bytes (const CreaseResult *r, const CreaseImage *rgb, guint8 *frame)
{
  gsize stride = 3 * (gsize) r->frame_width;

  for (int y = 0; y < r->frame_height; y++)
    crease_image_get_row (r->target, y, frame + y * stride);
  for (int y = 0; y < r->height; y++)
    crease_image_get_row (rgb, y, frame + (gsize) (r->frame_y + y) * stride + 3 * (gsize) r->frame_x);
}

static void
prefix_frame (GError **error, int t)
{
  if (error && *error)
    g_prefix_error (error, "Frame %d: ", t + 1);
}

static gboolean
run_frame (CreasePipeline *p, CreaseSequence *s, const CreaseTrack *track,
           const CreaseInputs *target, const CreaseSequenceFrames *frames,
           CreaseMethods method, CreaseImage *neutral, int t, CreaseResult **result,
           double *run_ms, GError **error)
{
  CreaseInputs in;
  gint64 start;
  gboolean ok;

  ok = frame_inputs (s, track, target, frames, neutral, t, &in, error);
  start = g_get_monotonic_time ();
  if (ok)
    *result = crease_pipeline_run (p, &in, method, CREASE_RUN_EXACT | CREASE_RUN_IMAGE_ONLY,
                                   NULL, error);
  *run_ms = crease_ms_since (start);
  crease_inputs_clear (&in);
  return ok && *result != NULL;
}

static void
stats_init (CreaseSequenceStats *st, int n)
{
  memset (st, 0, sizeof *st);
  st->n_frames = n;
  st->frame_flicker = g_new (double, n);
  st->frame_repairs = g_new0 (int, n);
  st->frame_ms = g_new0 (double, n);
  for (int t = 0; t < n; t++)
    st->frame_flicker[t] = NAN;
  st->flicker = st->region_flicker = st->smoothness = NAN;
  st->cold_stages = timings_new ();
  st->warm_stages = timings_new ();
}

static void
stats_finish (CreaseSequenceStats *st, const Measure *m, double warm_sum)
{
  st->flicker = m->flicker_n ? m->flicker_sum / m->flicker_n : NAN;
  st->region_flicker = m->region_n ? m->region_sum / m->region_n : NAN;
  st->smoothness = m->smooth_n ? m->smooth_sum / m->smooth_n : NAN;
  st->static_pixels = m->flicker_n;
  st->region_pixels = m->region_n;
  st->warm_ms = st->n_frames > 1 ? warm_sum / (st->n_frames - 1) : NAN;
  for (guint k = 0; k < st->warm_stages->len && st->n_frames > 1; k++)
    g_array_index (st->warm_stages, CreaseTiming, k).ms /= st->n_frames - 1;
}

gboolean
crease_sequence_synth (CreasePipeline *p, CreaseSequence *s, const CreaseTrack *track,
                       const CreaseInputs *target, const CreaseSequenceFrames *frames,
                       CreaseMethods method, CreaseFrameFunc func, gpointer data,
                       GCancellable *cancellable, CreaseSequenceStats *st, GError **error)
{
  int n = crease_sequence_n_frames (s);
  const CreaseImage *tn = target->image[CREASE_ROLE_TN];
  g_autoptr (CreaseImage) neutral = NULL;
  g_autofree guint8 *frame = g_malloc (3 * (gsize) tn->width * tn->height);
  double warm_sum = 0;
  Measure m;
  gboolean ok = TRUE;

  g_return_val_if_fail (track->n_frames == n, FALSE);
  g_return_val_if_fail (frames->neutral >= 0 && frames->neutral < n, FALSE);
  g_return_val_if_fail (frames->key >= 0 && frames->key < n, FALSE);
  stats_init (st, n);
  neutral = crease_sequence_read (s, frames->neutral, error);
  if (neutral == NULL)
    return FALSE;
  measure_init (&m, tn->width, tn->height);
  for (int t = 0; t < n && ok; t++)
    {
      g_autoptr (CreaseResult) r = NULL;
      CreaseImage *rgb = NULL;
      gint64 start = g_get_monotonic_time ();
      double run_ms;

      if (g_cancellable_set_error_if_cancelled (cancellable, error))
        {
          ok = FALSE;
          break;
        }
      ok = run_frame (p, s, track, target, frames, method, neutral, t, &r, &run_ms, error);
      if (!ok)
        {
          prefix_frame (error, t);
          break;
        }
      *(t == 0 ? &st->cold_ms : &warm_sum) += run_ms;
      add_timings (t == 0 ? st->cold_stages : st->warm_stages, r);
      crease_result_method (r, method, &rgb, NULL, NULL, NULL);
      frame_bytes (r, rgb ? rgb : r->warp, frame);
      st->frame_flicker[t] = measure_add (&m, p, r, frame);
      st->frame_repairs[t] = r->repairs->len;
      st->frame_ms[t] = crease_ms_since (start);
      start = g_get_monotonic_time ();
      ok = func (frame, tn->width, tn->height, t, data, error);
      st->callback_ms += crease_ms_since (start);
    }
  stats_finish (st, &m, warm_sum);
  measure_clear (&m);
  return ok;
}
