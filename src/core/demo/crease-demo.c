/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The built-in demo: the three faces of the parametric model and crease_demo_generate();
 * crease-demo-face.c is the model's geometry, crease-demo-render.c draws it. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <math.h>
#include <string.h>

#include "crease-demo.h"
#include "crease-error.h"
#include "crease-demo-private.h"
#include "crease-parallel.h"

#define DEMO_MIN_SIZE 256
#define DEMO_MAX_SIZE 4096
/* Each render holds 24 bytes per pixel of scratch: above this size one at a time. */
#define DEMO_PARALLEL_SIZE 2048

static void
set3 (float dest[3], double r, double g, double b)
{
  dest[0] = r;
  dest[1] = g;
  dest[2] = b;
}

/* The source face; @smile 0 is neutral, 1 the smile with its creases. */
static void
face_source (double s, double smile, Face *f)
{
  memset (f, 0, sizeof *f);
  f->s = s;
  f->cx = 0.5 * s;
  f->cy = 0.51 * s;
  f->a = 0.265 * s;
  f->b = 0.34 * s;
  f->jaw = 0.32;
  f->eye_y = 0.465 * s;
  f->eye_dx = 0.098 * s;
  f->eye_w = 0.044 * s;
  f->eye_up = 0.019 * s * (1 - 0.1 * smile);
  f->eye_low = 0.012 * s * (1 - 0.4 * smile);
  f->eye_tilt = 0.004 * s;
  f->brow_dy = 0.06 * s;
  f->brow_w = 0.056 * s;
  f->brow_arch = 0.016 * s;
  f->brow_thick = 0.016 * s;
  f->nose_top = 0.452 * s;
  f->nose_tip = 0.595 * s;
  f->nose_w = 0.031 * s * (1 + 0.08 * smile);
  f->nose_h = 0.042 * s;
  f->mouth_y = 0.69 * s;
  f->mouth_w = 0.076 * s * (1 + 0.08 * smile);
  f->lip_up = 0.016 * s * (1 - 0.3 * smile);
  f->lip_low = 0.02 * s * (1 - 0.15 * smile);
  f->lip_gap = (0.004 + 0.018 * smile) * s;
  f->lip_lift = 0.016 * s * smile;
  f->cheek_dx = 0.112 * s;
  f->cheek_y = (0.578 - 0.02 * smile) * s;
  f->cheek_h = 0.02 * s * (1 + 0.6 * smile);
  f->creases = smile > 0;
  set3 (f->skin, 0.88, 0.68, 0.56);
  set3 (f->lip, 0.72, 0.36, 0.36);
  set3 (f->brow, 0.28, 0.18, 0.12);
  set3 (f->iris, 0.30, 0.45, 0.55);
  set3 (f->hair, 0.36, 0.24, 0.15);
  set3 (f->cloth, 0.22, 0.30, 0.45);
  set3 (f->bg_top, 0.62, 0.66, 0.70);
  set3 (f->bg_bottom, 0.42, 0.45, 0.50);
  f->light[0] = -0.45;
  f->light[1] = -0.55;
  f->light[2] = 0.70;
  f->seed = 1;
}

/* The target: another person (wider face, wider-set eyes, longer nose, fuller lips),
 * another complexion, lit from the upper right. */
static void
face_target (double s, Face *f)
{
  face_source (s, 0, f);
  f->cy = 0.515 * s;
  f->a = 0.285 * s;
  f->b = 0.325 * s;
  f->jaw = 0.22;
  f->eye_y = 0.47 * s;
  f->eye_dx = 0.107 * s;
  f->eye_w = 0.041 * s;
  f->eye_up = 0.016 * s;
  f->eye_low = 0.011 * s;
  f->eye_tilt = 0.002 * s;
  f->brow_dy = 0.055 * s;
  f->brow_w = 0.06 * s;
  f->brow_arch = 0.008 * s;
  f->brow_thick = 0.019 * s;
  f->nose_top = 0.458 * s;
  f->nose_tip = 0.603 * s;
  f->nose_w = 0.036 * s;
  f->nose_h = 0.038 * s;
  f->mouth_y = 0.694 * s;
  f->mouth_w = 0.089 * s;
  f->lip_up = 0.019 * s;
  f->lip_low = 0.024 * s;
  f->cheek_dx = 0.12 * s;
  f->cheek_y = 0.585 * s;
  set3 (f->skin, 0.66, 0.47, 0.35);
  set3 (f->lip, 0.60, 0.28, 0.27);
  set3 (f->brow, 0.10, 0.08, 0.07);
  set3 (f->iris, 0.30, 0.20, 0.12);
  set3 (f->hair, 0.09, 0.08, 0.08);
  set3 (f->cloth, 0.55, 0.25, 0.20);
  set3 (f->bg_top, 0.70, 0.68, 0.60);
  set3 (f->bg_bottom, 0.50, 0.48, 0.42);
  f->light[0] = 0.55;
  f->light[1] = -0.35;
  f->light[2] = 0.76;
  f->seed = 2;
}

typedef struct {
  int size;
  const Face *face;
  CreaseImage *image;
} RenderJob;

static void
render_job (guint index, guint n, gpointer data)
{
  RenderJob *job = (RenderJob *) data + index;

  job->image = crease_demo_render (job->size, job->face);
}

static CreaseLandmarks *
landmarks_of (const Face *f)
{
  CreaseLandmarks *landmarks = crease_landmarks_new (CREASE_N_IBUG);

  crease_demo_face_landmarks (f, landmarks->points);
  return landmarks;
}

gboolean
crease_demo_generate (int size, CreaseInputs *inputs, GError **error)
{
  Face faces[3];
  RenderJob jobs[3];

  g_return_val_if_fail (inputs != NULL, FALSE);
  g_return_val_if_fail (error == NULL || *error == NULL, FALSE);

  if (size < DEMO_MIN_SIZE || size > DEMO_MAX_SIZE)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   _("Demo size %d is not supported: choose between %d and %d pixels"),
                   size, DEMO_MIN_SIZE, DEMO_MAX_SIZE);
      return FALSE;
    }
  face_source (size, 0, &faces[CREASE_ROLE_SN]);
  face_source (size, 1, &faces[CREASE_ROLE_SE]);
  face_target (size, &faces[CREASE_ROLE_TN]);
  /* The three renders are independent; in parallel the editor starts sooner. */
  for (int role = 0; role < 3; role++)
    jobs[role] = (RenderJob) { size, &faces[role], NULL };
  if (size <= DEMO_PARALLEL_SIZE)
    crease_parallel_for (3, render_job, jobs);
  else
    for (guint role = 0; role < 3; role++)
      render_job (role, 3, jobs);
  crease_inputs_clear (inputs);
  for (int role = 0; role < 3; role++)
    {
      inputs->image[role] = jobs[role].image;
      inputs->landmarks[role] = landmarks_of (&faces[role]);
    }
  inputs->labels = crease_labels_new (size, size);
  crease_demo_paint_labels (inputs->labels, &faces[CREASE_ROLE_SE]);
  crease_params_init (&inputs->params);
  /* The drawn faces have no skin that changes with the expression (their grain is a hash
   * of the pixel): the paper's detail and geometry, on which the tests that draw them
   * measure. */
  inputs->params.detail = CREASE_DETAIL_ALL;
  inputs->params.geometry = CREASE_GEOMETRY_DAWF;
  return TRUE;
}
