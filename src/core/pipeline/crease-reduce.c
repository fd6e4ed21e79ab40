/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Inputs reduced by a power of two for drag previews, with a cache of the reduced photos. */
#include "config.h"

#include "crease-reduce.h"
#include "crease-repair.h"

/* Pixel (@x, @y) of channel @c of either kind. */
static inline float
value_at (const CreaseImage *image, const float *plane, int c, int x, int y)
{
  if (plane == NULL)
    return crease_image_compact_row (image, y)[3 * (gsize) x + c];
  return plane[(gsize) y * image->width + x];
}

CreaseImage *
crease_image_reduce (const CreaseImage *image, int factor)
{
  int w = (image->width + factor - 1) / factor, h = (image->height + factor - 1) / factor;
  CreaseImage *out = crease_image_new (w, h, image->channels);

  /* A compact photo reduces to the floats its float copy would give. The reduction stays
   * float, box averages being fractions: 12 / factor² bytes a pixel of the frame, made
   * once a photo and kept by the reducer. */
  for (int c = 0; c < image->channels; c++)
    {
      const float *src = crease_image_is_compact (image) ? NULL : crease_image_plane (image, c);
      float *dst = crease_image_plane (out, c);

      for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
          {
            int y1 = MIN ((y + 1) * factor, image->height), x1 = MIN ((x + 1) * factor, image->width);
            double sum = 0;

            for (int sy = y * factor; sy < y1; sy++)
              for (int sx = x * factor; sx < x1; sx++)
                sum += value_at (image, src, c, sx, sy);
            dst[(gsize) y * w + x] = sum / ((y1 - y * factor) * (x1 - x * factor));
          }
    }
  return out;
}

CreaseLabels *
crease_labels_reduce (const CreaseLabels *labels, int factor)
{
  int w = (labels->width + factor - 1) / factor, h = (labels->height + factor - 1) / factor;
  CreaseLabels *out = crease_labels_new (w, h);

  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++)
      {
        int sx = MIN (x * factor + factor / 2, labels->width - 1);
        int sy = MIN (y * factor + factor / 2, labels->height - 1);

        out->data[(gsize) y * w + x] = labels->data[(gsize) sy * labels->width + sx];
      }
  return out;
}

void
crease_landmarks_reduce (CreaseLandmarks *landmarks, int factor)
{
  for (int i = 0; i < landmarks->n; i++)
    {
      landmarks->points[i].x = (landmarks->points[i].x + 0.5) / factor - 0.5;
      landmarks->points[i].y = (landmarks->points[i].y + 0.5) / factor - 0.5;
    }
}

void
crease_landmarks_expand (CreaseLandmarks *landmarks, int factor)
{
  for (int i = 0; i < landmarks->n; i++)
    {
      landmarks->points[i].x = (landmarks->points[i].x + 0.5) * factor - 0.5;
      landmarks->points[i].y = (landmarks->points[i].y + 0.5) * factor - 0.5;
    }
}

/* Whether every face of @in, reduced @factor times, passes the IOD refusal of
 * crease_landmarks_repair(): the same reduced landmarks, the same test. */
static gboolean
faces_stay_large (const CreaseInputs *in, int factor)
{
  for (int r = 0; r < 3; r++)
    if (in->landmarks[r] != NULL)
      {
        g_autoptr (CreaseLandmarks) reduced = crease_landmarks_copy (in->landmarks[r]);

        crease_landmarks_reduce (reduced, factor);
        if (!(crease_landmarks_iod (reduced) >= CREASE_MIN_IOD))
          return FALSE;
      }
  return TRUE;
}

int
crease_reduction_for (const CreaseInputs *in, int factor)
{
  int f = 1;

  while (f * 2 <= factor && faces_stay_large (in, f * 2))
    f *= 2;
  return f;
}

void
crease_landmarks_expand_from (CreaseLandmarks *landmarks, const CreaseLandmarks *original,
                              int factor)
{
  g_autoptr (CreaseLandmarks) reduced = crease_landmarks_copy (original);
  g_autoptr (CreaseLandmarks) given = crease_landmarks_copy (landmarks);

  g_return_if_fail (original->n == landmarks->n);
  crease_landmarks_reduce (reduced, factor);
  crease_landmarks_expand (landmarks, factor);
  for (int i = 0; i < landmarks->n; i++)
    if (given->points[i].x == reduced->points[i].x && given->points[i].y == reduced->points[i].y)
      landmarks->points[i] = original->points[i];
}

struct _CreaseReducer {
  int factor;
  CreaseImage *source[3];
  CreaseImage *reduced[3];
  CreaseLabels *source_labels;     /* kept to compare with when the map has no stamp */
  guint64 labels_stamp;
  CreaseLabels *reduced_labels;
};

CreaseReducer *
crease_reducer_new (void)
{
  return g_new0 (CreaseReducer, 1);
}

static void
forget (CreaseReducer *self)
{
  for (int r = 0; r < 3; r++)
    {
      g_clear_pointer (&self->source[r], crease_image_unref);
      g_clear_pointer (&self->reduced[r], crease_image_unref);
    }
  g_clear_pointer (&self->source_labels, crease_labels_free);
  g_clear_pointer (&self->reduced_labels, crease_labels_free);
  self->labels_stamp = 0;
}

void
crease_reducer_free (CreaseReducer *self)
{
  if (self == NULL)
    return;
  forget (self);
  g_free (self);
}

/* Whether @in's map is the one reduced last: by its stamp, else compared. */
static gboolean
same_labels (const CreaseReducer *self, const CreaseInputs *in)
{
  if (self->reduced_labels == NULL)
    return FALSE;
  if (in->labels_stamp != 0)
    return in->labels_stamp == self->labels_stamp;
  return self->source_labels != NULL && crease_labels_equal (self->source_labels, in->labels);
}

void
crease_reducer_reduce (CreaseReducer *self, const CreaseInputs *in, int factor,
                       CreaseInputs *out)
{
  if (factor != self->factor)
    {
      forget (self);
      self->factor = factor;
    }
  crease_inputs_init (out);
  out->params = in->params;
  for (int r = 0; r < 3; r++)
    {
      /* Photos are immutable and shared: the same pointer is the same photo. */
      if (in->image[r] != self->source[r])
        {
          g_clear_pointer (&self->source[r], crease_image_unref);
          g_clear_pointer (&self->reduced[r], crease_image_unref);
          if (in->image[r] != NULL)
            {
              self->source[r] = crease_image_ref (in->image[r]);
              self->reduced[r] = crease_image_reduce (in->image[r], factor);
            }
        }
      if (self->reduced[r] != NULL)
        out->image[r] = crease_image_ref (self->reduced[r]);
      if (in->landmarks[r] != NULL)
        {
          out->landmarks[r] = crease_landmarks_copy (in->landmarks[r]);
          crease_landmarks_reduce (out->landmarks[r], factor);
        }
    }
  if (in->labels != NULL && !same_labels (self, in))
    {
      g_clear_pointer (&self->source_labels, crease_labels_free);
      g_clear_pointer (&self->reduced_labels, crease_labels_free);
      /* A stamped map needs no frame-sized copy to be told from the next one. */
      if (in->labels_stamp == 0)
        self->source_labels = crease_labels_copy (in->labels);
      self->labels_stamp = in->labels_stamp;
      self->reduced_labels = crease_labels_reduce (in->labels, factor);
    }
  if (in->labels != NULL)
    out->labels = crease_labels_copy (self->reduced_labels);
}
