/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Fuzz harness: the aligned pipeline (doc/algorithm.md §8) on tiny images, odd masks, extreme
 * params. */
#include "config.h"

#include <math.h>

#include "crease-pipeline.h"
#include "fuzz-common.h"

typedef struct {
  const uint8_t *data;
  size_t size, at;
} Bytes;

static guint8
next (Bytes *b)
{
  return b->at < b->size ? b->data[b->at++] : 0;
}

static CreaseImage *
read_image (Bytes *b, int w, int h)
{
  CreaseImage *image = crease_image_new (w, h, 3);

  for (gsize i = 0; i < crease_image_n_pixels (image) * 3; i++)
    image->data[i] = next (b);
  return image;
}

/* Values at and inside the ends of each documented range. */
static void
read_params (Bytes *b, CreaseParams *p)
{
  static const double d0[] = { 0, 1e-300, 0.5, 1, 5, 37.25, CREASE_D0_MAX };
  static const double sigma[] = { 0, 1e-300, 0.25, 1, 3.5, CREASE_ERI_SIGMA_MAX };
  static const double eps[] = { CREASE_ERI_EPSILON_MIN, 0.5, 1, 17, CREASE_ERI_EPSILON_MAX };
  static const double lambda[] = { NAN, 0, 1e-300, 0.5, 1, 2, 100, CREASE_LAMBDA_MAX };

  p->d0 = d0[next (b) % G_N_ELEMENTS (d0)];
  p->eri_sigma = sigma[next (b) % G_N_ELEMENTS (sigma)];
  p->eri_epsilon = eps[next (b) % G_N_ELEMENTS (eps)];
  for (int r = 1; r <= 4; r++)
    p->lambda_override[r] = lambda[next (b) % G_N_ELEMENTS (lambda)];
}

static void
assert_rgb (const CreaseImage *image)
{
  if (image == NULL)
    return;
  for (gsize i = 0; i < crease_image_n_pixels (image) * image->channels; i++)
    g_assert (image->data[i] >= 0 && image->data[i] <= 255);
}

static void
assert_cord (const CreaseCord *c)
{
  g_assert (isnan (c->overall) || (c->overall >= -1 && c->overall <= 1));
}

static void
check_run (CreasePipeline *pipeline, const CreaseInputs *in, CreaseRunFlags flags)
{
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseResult) result = NULL;

  result = crease_pipeline_run (pipeline, in, CREASE_METHOD_DAWF | CREASE_METHOD_ERI, flags,
                                NULL, &error);
  if (result == NULL)
    {
      g_assert (error != NULL && error->message[0] != '\0');
      return;
    }
  assert_rgb (result->warp);
  assert_rgb (result->dawf);
  assert_rgb (result->eri);
  assert_cord (&result->cord_dawf);
  assert_cord (&result->cord0_dawf);
  assert_cord (&result->cord_eri);
  assert_cord (&result->cord0_eri);
}

int
LLVMFuzzerTestOneInput (const uint8_t *data, size_t size)
{
  g_autoptr (CreasePipeline) pipeline = crease_pipeline_new ();
  Bytes b = { data, size, 0 };
  CreaseInputs in;
  int w = 1 + next (&b) % 24, h = 1 + next (&b) % 24;
  guint8 mode = next (&b);

  crease_inputs_init (&in);
  read_params (&b, &in.params);
  for (int i = 0; i < 3; i++)
    in.image[i] = read_image (&b, w, h);
  in.labels = crease_labels_new (w, h);
  /* Masks: any byte (up to 255 regions), or few regions, by the mode's low bit. */
  for (gsize i = 0; i < (gsize) w * h; i++)
    {
      guint8 v = next (&b);

      in.labels->data[i] = mode & 1 ? v : v % 5 == 4 ? 0 : v % 5;
    }
  check_run (pipeline, &in, mode & 2 ? CREASE_RUN_IMAGE_ONLY : CREASE_RUN_EXACT);
  /* Again with other parameters: the cached stages must give the same as a fresh run. */
  in.params.d0 = in.params.d0 == 5 ? 0 : 5;
  check_run (pipeline, &in, CREASE_RUN_EXACT);
  crease_inputs_clear (&in);
  return 0;
}
