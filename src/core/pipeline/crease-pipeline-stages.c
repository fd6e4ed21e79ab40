/* SPDX-License-Identifier: GPL-3.0-or-later */
/* What every stage of the pipeline shares: its cache keys and production stamps, its
 * timer, and output buffers rewritten in place once no result holds them. */
#include "config.h"

#include <string.h>

#include "crease-parallel.h"
#include "crease-pipeline-private.h"

gboolean
crease_stage_stale (Stage *stage, const guint64 *keys, int n_keys)
{
  gboolean stale = stage->out == 0;

  g_assert (n_keys <= MAX_KEYS);
  for (int i = 0; i < n_keys; i++)
    if (stage->keys[i] != keys[i])
      stale = TRUE;
  memcpy (stage->keys, keys, n_keys * sizeof (guint64));
  return stale;
}

void
crease_stage_produced (CreasePipeline *p, Stage *stage)
{
  stage->out = ++p->clock;
}

void
crease_stage_invalidate (Stage *stage)
{
  stage->out = 0;
  memset (stage->keys, 0, sizeof stage->keys);
}

double
crease_ms_since (gint64 start)
{
  return (g_get_monotonic_time () - start) / 1000.0;
}

/* The image in @slot when no result holds it any more, else a new one: an output is
 * rewritten in place only where nobody can see it change, which spares the page faults
 * of fresh full-size buffers on every run of a drag. */
static CreaseImage *
writable (CreaseImage **slot, int width, int height, int channels, gboolean *kept,
          gboolean zeroed)
{
  CreaseImage *image = *slot;
  gboolean same = image && image->width == width && image->height == height
                  && image->channels == channels
                  && g_atomic_ref_count_compare (&image->ref_count, 1);

  if (kept)
    *kept = same;
  if (same)
    return image;
  g_clear_pointer (slot, crease_image_unref);
  *slot = zeroed ? crease_image_new (width, height, channels)
                 : crease_image_new_unset (width, height, channels);
  return *slot;
}

CreaseImage *
crease_pipeline_writable (CreaseImage **slot, int width, int height, int channels)
{
  return writable (slot, width, height, channels, NULL, TRUE);
}

CreaseImage *
crease_pipeline_writable_unset (CreaseImage **slot, int width, int height, int channels)
{
  return writable (slot, width, height, channels, NULL, FALSE);
}

CreaseImage *
crease_pipeline_writable_kept (CreaseImage **slot, int width, int height, int channels,
                               gboolean *kept)
{
  return writable (slot, width, height, channels, kept, FALSE);
}

float *
crease_pipeline_floats (float **slot, gsize *len, gsize n)
{
  if (*slot == NULL || *len != n)
    {
      g_free (*slot);
      *slot = crease_alloc_floats_unset (n);
      *len = n;
    }
  return *slot;
}

guint64
crease_pipeline_intensity_key (const CreasePipeline *p)
{
  guint64 bits;

  memcpy (&bits, &p->intensity, sizeof bits);
  return bits;
}
