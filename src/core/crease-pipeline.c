/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The staged job from the document to the result, each stage cached by what it read. */
#include "config.h"

#include <math.h>
#include <string.h>

#include "crease-dawf.h"
#include "crease-error.h"
#include "crease-eri.h"
#include "crease-mesh.h"
#include "crease-pipeline.h"
#include "crease-transfer.h"
#include "crease-warp.h"

/* A stage remembers the stamps of what it read and the stamp of what it produced; a
 * stamp is a number from one counter, so "changed" is "has a new stamp". */
#define MAX_KEYS 8

typedef struct {
  guint64 keys[MAX_KEYS];
  guint64 out;
} Stage;

struct _CreasePipeline {
  guint64 clock;

  /* Inputs of the last run, to tell what changed. */
  CreaseImage *image[3];
  CreaseLandmarks *landmarks[3];
  CreaseLabels *labels;
  gboolean aligned;
  Stage input_image[3], input_landmarks[3], input_labels;

  CreaseImage *yuv[3];              /* SN, SE: Y only; TN: Y, U, V */
  Stage yuv_stage[3];

  CreaseLandmarks *landmarks_te;
  GPtrArray *transfer_warnings;
  Stage transfer_stage;

  CreaseTopology *topology;
  Stage topology_stage;

  CreaseMesh *mesh[CREASE_N_ROLES];
  Stage mesh_stage[CREASE_N_ROLES];

  CreaseWarpMap *map[3];
  Stage map_stage[3];

  CreaseImage *plane[3];            /* on the te grid */
  Stage plane_stage[3];

  CreaseLabels *labels_te;
  Stage labels_stage;

  float *dist;
  Stage dist_stage;
  double lambda_r[CREASE_MAX_REGIONS];
  GPtrArray *lambda_warnings;
  Stage lambda_stage;

  float *lambda_map;
  double lambda_used[CREASE_MAX_REGIONS];
  CreaseParams lambda_params;
  Stage lambda_map_stage;

  CreaseDawfSolver *solver;
  Stage solver_stage;

  CreaseImage *y_dawf, *y_eri;
  Stage dawf_stage, eri_stage;
  double eri_sigma, eri_epsilon;

  /* Outputs, rewritten in place once no result holds them (see writable()). */
  CreaseImage *warp_rgb, *d_src;
  Stage warp_rgb_stage, d_src_stage;
  CreaseImage *out_rgb[2], *out_d_syn[2];     /* [0] DaWF, [1] ERI */
  guint64 out_warp_stamp[2], out_labels_stamp[2];  /* what is outside BM in them */
  CreaseCord out_cord[2], out_cord0[2];
  Stage out_stage[2];
  GArray *bm_pixels;                          /* guint32 indices of BM on the te grid */

  GArray *folded;
  CreaseRole folded_role;
};

static const char *role_names[CREASE_N_ROLES] = {
  "source neutral", "source expression", "target neutral", "result",
};

const char *
crease_role_name (CreaseRole role)
{
  g_return_val_if_fail (role < CREASE_N_ROLES, "?");
  return role_names[role];
}

void
crease_params_init (CreaseParams *params)
{
  params->d0 = 5.0;
  params->eri_sigma = 1.0;
  params->eri_epsilon = 1.0;
  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    params->lambda_override[r] = NAN;
}

void
crease_inputs_init (CreaseInputs *inputs)
{
  memset (inputs, 0, sizeof *inputs);
  crease_params_init (&inputs->params);
}

void
crease_inputs_copy (const CreaseInputs *src, CreaseInputs *dest)
{
  crease_inputs_init (dest);
  for (int i = 0; i < 3; i++)
    {
      dest->image[i] = src->image[i] ? crease_image_ref (src->image[i]) : NULL;
      dest->landmarks[i] = src->landmarks[i] ? crease_landmarks_copy (src->landmarks[i]) : NULL;
    }
  dest->labels = src->labels ? crease_labels_copy (src->labels) : NULL;
  dest->params = src->params;
}

void
crease_inputs_clear (CreaseInputs *inputs)
{
  for (int i = 0; i < 3; i++)
    {
      g_clear_pointer (&inputs->image[i], crease_image_unref);
      g_clear_pointer (&inputs->landmarks[i], crease_landmarks_free);
    }
  g_clear_pointer (&inputs->labels, crease_labels_free);
}

gboolean
crease_inputs_aligned (const CreaseInputs *inputs)
{
  return !inputs->landmarks[0] && !inputs->landmarks[1] && !inputs->landmarks[2];
}

/* Result */

void
crease_result_free (CreaseResult *result)
{
  if (result == NULL)
    return;
  g_clear_pointer (&result->landmarks_te, crease_landmarks_free);
  g_clear_pointer (&result->labels, crease_labels_free);
  g_clear_pointer (&result->warp, crease_image_unref);
  g_clear_pointer (&result->dawf, crease_image_unref);
  g_clear_pointer (&result->eri, crease_image_unref);
  g_clear_pointer (&result->d_src, crease_image_unref);
  g_clear_pointer (&result->d_syn_dawf, crease_image_unref);
  g_clear_pointer (&result->d_syn_eri, crease_image_unref);
  g_clear_pointer (&result->timings, g_array_unref);
  g_clear_pointer (&result->warnings, g_ptr_array_unref);
  g_free (result);
}

static void
timing_clear (gpointer data)
{
  g_free (((CreaseTiming *) data)->stage);
}

CreaseResult *
crease_result_new (void)
{
  CreaseResult *result = g_new0 (CreaseResult, 1);

  result->timings = g_array_new (FALSE, TRUE, sizeof (CreaseTiming));
  g_array_set_clear_func (result->timings, timing_clear);
  result->warnings = g_ptr_array_new_with_free_func (g_free);
  return result;
}

void
crease_result_add_timing (CreaseResult *result, const char *stage, double ms)
{
  CreaseTiming timing;

  for (guint i = 0; i < result->timings->len; i++)
    {
      CreaseTiming *t = &g_array_index (result->timings, CreaseTiming, i);
      if (g_str_equal (t->stage, stage))
        {
          t->ms += ms;
          return;
        }
    }
  timing.stage = g_strdup (stage);
  timing.ms = ms;
  g_array_append_val (result->timings, timing);
}

double
crease_result_total_ms (const CreaseResult *result)
{
  double total = 0;

  for (guint i = 0; i < result->timings->len; i++)
    total += g_array_index (result->timings, CreaseTiming, i).ms;
  return total;
}

/* Stages */

/* TRUE when the stage must run: some key differs from last time. Stores the keys. */
static gboolean
stage_stale (Stage *stage, const guint64 *keys, int n_keys)
{
  gboolean stale = stage->out == 0;

  g_assert (n_keys <= MAX_KEYS);
  for (int i = 0; i < n_keys; i++)
    if (stage->keys[i] != keys[i])
      stale = TRUE;
  memcpy (stage->keys, keys, n_keys * sizeof (guint64));
  return stale;
}

static void
stage_produced (CreasePipeline *p, Stage *stage)
{
  stage->out = ++p->clock;
}

/* Marks a stage that failed, so the next run retries it whatever its keys. */
static void
stage_invalidate (Stage *stage)
{
  stage->out = 0;
  memset (stage->keys, 0, sizeof stage->keys);
}

CreasePipeline *
crease_pipeline_new (void)
{
  CreasePipeline *p = g_new0 (CreasePipeline, 1);

  p->folded = g_array_new (FALSE, FALSE, sizeof (int));
  p->bm_pixels = g_array_new (FALSE, FALSE, sizeof (guint32));
  return p;
}

static void
drop_geometry (CreasePipeline *p)
{
  g_clear_pointer (&p->landmarks_te, crease_landmarks_free);
  g_clear_pointer (&p->transfer_warnings, g_ptr_array_unref);
  g_clear_pointer (&p->topology, crease_topology_free);
  for (int i = 0; i < CREASE_N_ROLES; i++)
    g_clear_pointer (&p->mesh[i], crease_mesh_free);
  for (int i = 0; i < 3; i++)
    g_clear_pointer (&p->map[i], crease_warp_map_free);
}

void
crease_pipeline_free (CreasePipeline *p)
{
  if (p == NULL)
    return;
  drop_geometry (p);
  for (int i = 0; i < 3; i++)
    {
      g_clear_pointer (&p->image[i], crease_image_unref);
      g_clear_pointer (&p->landmarks[i], crease_landmarks_free);
      g_clear_pointer (&p->yuv[i], crease_image_unref);
      g_clear_pointer (&p->plane[i], crease_image_unref);
    }
  g_clear_pointer (&p->labels, crease_labels_free);
  g_clear_pointer (&p->labels_te, crease_labels_free);
  g_clear_pointer (&p->dist, g_free);
  g_clear_pointer (&p->lambda_map, g_free);
  g_clear_pointer (&p->lambda_warnings, g_ptr_array_unref);
  g_clear_pointer (&p->solver, crease_dawf_solver_free);
  g_clear_pointer (&p->y_dawf, crease_image_unref);
  g_clear_pointer (&p->y_eri, crease_image_unref);
  g_clear_pointer (&p->warp_rgb, crease_image_unref);
  g_clear_pointer (&p->d_src, crease_image_unref);
  for (int m = 0; m < 2; m++)
    {
      g_clear_pointer (&p->out_rgb[m], crease_image_unref);
      g_clear_pointer (&p->out_d_syn[m], crease_image_unref);
    }
  g_array_unref (p->folded);
  g_array_unref (p->bm_pixels);
  g_free (p);
}

const GArray *
crease_pipeline_folded (CreasePipeline *p, CreaseRole *role)
{
  if (p->folded->len == 0)
    return NULL;
  if (role)
    *role = p->folded_role;
  return p->folded;
}

/* Checks */

static gboolean
check_images (const CreaseInputs *in, GError **error)
{
  for (int i = 0; i < 3; i++)
    if (in->image[i] == NULL)
      {
        g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO,
                     "There is no %s photo: open one.", role_names[i]);
        return FALSE;
      }
  if (in->labels == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_REGIONS,
                   "There is no region map: paint at least one wrinkle region on the "
                   "source expression.");
      return FALSE;
    }
  return crease_labels_check (in->labels, in->image[CREASE_ROLE_SE]->width,
                              in->image[CREASE_ROLE_SE]->height,
                              "the region map", error);
}

static gboolean
check_aligned (const CreaseInputs *in, GError **error)
{
  const CreaseImage *tn = in->image[CREASE_ROLE_TN];

  for (int i = 0; i < 2; i++)
    if (in->image[i]->width != tn->width || in->image[i]->height != tn->height)
      {
        g_set_error (error, CREASE_ERROR, CREASE_ERROR_SIZE_MISMATCH,
                     "Aligned images must share one size, but the %s photo is %d×%d and "
                     "the target neutral %d×%d: resample them, or give landmarks so that "
                     "Crease aligns them.", role_names[i], in->image[i]->width,
                     in->image[i]->height, tn->width, tn->height);
        return FALSE;
      }
  return TRUE;
}

static gboolean
check_landmarks (const CreaseInputs *in, GError **error)
{
  for (int i = 0; i < 3; i++)
    if (in->landmarks[i] == NULL)
      {
        g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                     "The %s photo has no landmarks: place them (or give a .pts file "
                     "beside the image).", role_names[i]);
        return FALSE;
      }
  for (int i = 0; i < 3; i++)
    {
      if (in->landmarks[i]->n != in->landmarks[CREASE_ROLE_TN]->n)
        {
          g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                       "The %s photo has %d landmarks but the target neutral %d: use "
                       "one scheme (68, or 79 with the forehead) for all three.",
                       role_names[i], in->landmarks[i]->n,
                       in->landmarks[CREASE_ROLE_TN]->n);
          return FALSE;
        }
      if (!crease_landmarks_check (in->landmarks[i], in->image[i]->width,
                                   in->image[i]->height, role_names[i], error))
        return FALSE;
    }
  return TRUE;
}

static gboolean
check_inputs (const CreaseInputs *in, GError **error)
{
  if (!check_images (in, error))
    return FALSE;
  if (crease_inputs_aligned (in))
    return check_aligned (in, error);
  return check_landmarks (in, error);
}

/* Change detection: a new stamp for every input that differs from the last run. */
static void
note_inputs (CreasePipeline *p, const CreaseInputs *in)
{
  for (int i = 0; i < 3; i++)
    {
      if (p->image[i] != in->image[i])
        {
          g_clear_pointer (&p->image[i], crease_image_unref);
          p->image[i] = crease_image_ref (in->image[i]);
          stage_produced (p, &p->input_image[i]);
        }
      if (p->input_landmarks[i].out == 0
          || (p->landmarks[i] == NULL) != (in->landmarks[i] == NULL)
          || (p->landmarks[i] && !crease_landmarks_equal (p->landmarks[i], in->landmarks[i])))
        {
          g_clear_pointer (&p->landmarks[i], crease_landmarks_free);
          if (in->landmarks[i])
            p->landmarks[i] = crease_landmarks_copy (in->landmarks[i]);
          stage_produced (p, &p->input_landmarks[i]);
        }
    }
  if (p->labels == NULL || !crease_labels_equal (p->labels, in->labels))
    {
      g_clear_pointer (&p->labels, crease_labels_free);
      p->labels = crease_labels_copy (in->labels);
      stage_produced (p, &p->input_labels);
    }
  if (p->aligned != crease_inputs_aligned (in))
    {
      p->aligned = crease_inputs_aligned (in);
      drop_geometry (p);
      memset (&p->labels_stage, 0, sizeof p->labels_stage);
      for (int i = 0; i < 3; i++)
        memset (&p->plane_stage[i], 0, sizeof p->plane_stage[i]);
    }
}

/* A timer for one stage: ms since @start. */
static double
ms_since (gint64 start)
{
  return (g_get_monotonic_time () - start) / 1000.0;
}

typedef struct {
  const CreaseImage *rgb;
  gboolean full;        /* Y, U, V; else Y alone */
  CreaseImage *out;
} YuvJob;

static gpointer
yuv_job (gpointer data)
{
  YuvJob *job = data;

  job->out = job->full ? crease_image_rgb_to_yuv (job->rgb) : crease_image_luma (job->rgb);
  return NULL;
}

/* The three conversions are independent: each new photo gets a thread of its own. */
static void
run_yuv (CreasePipeline *p, CreaseResult *result)
{
  gint64 start = g_get_monotonic_time ();
  YuvJob jobs[3] = { { 0 } };
  GThread *threads[3] = { NULL };
  gboolean ran = FALSE;

  for (int i = 0; i < 3; i++)
    {
      guint64 keys[] = { p->input_image[i].out };
      if (!stage_stale (&p->yuv_stage[i], keys, 1))
        continue;
      jobs[i].rgb = p->image[i];
      jobs[i].full = i == CREASE_ROLE_TN;
      threads[i] = g_thread_new ("crease-yuv", yuv_job, &jobs[i]);
      ran = TRUE;
    }
  for (int i = 0; i < 3; i++)
    if (threads[i])
      {
        g_thread_join (threads[i]);
        g_clear_pointer (&p->yuv[i], crease_image_unref);
        p->yuv[i] = jobs[i].out;
        stage_produced (p, &p->yuv_stage[i]);
      }
  if (ran)
    crease_result_add_timing (result, "yuv", ms_since (start));
}

static void
copy_warnings (GPtrArray *from, GPtrArray *to)
{
  for (guint i = 0; from && i < from->len; i++)
    g_ptr_array_add (to, g_strdup (g_ptr_array_index (from, i)));
}

static gboolean
run_transfer (CreasePipeline *p, CreaseResult *result, GError **error)
{
  guint64 keys[] = { p->input_landmarks[0].out, p->input_landmarks[1].out,
                     p->input_landmarks[2].out };
  gint64 start = g_get_monotonic_time ();

  if (stage_stale (&p->transfer_stage, keys, 3))
    {
      g_clear_pointer (&p->landmarks_te, crease_landmarks_free);
      g_clear_pointer (&p->transfer_warnings, g_ptr_array_unref);
      p->transfer_warnings = g_ptr_array_new_with_free_func (g_free);
      p->landmarks_te = crease_transfer (p->landmarks[CREASE_ROLE_SN],
                                         p->landmarks[CREASE_ROLE_SE],
                                         p->landmarks[CREASE_ROLE_TN],
                                         p->transfer_warnings, error);
      if (p->landmarks_te == NULL)
        {
          stage_invalidate (&p->transfer_stage);
          return FALSE;
        }
      stage_produced (p, &p->transfer_stage);
      crease_result_add_timing (result, "transfer", ms_since (start));
    }
  copy_warnings (p->transfer_warnings, result->warnings);
  return TRUE;
}

static gboolean
run_topology (CreasePipeline *p, CreaseResult *result, GError **error)
{
  const CreaseImage *tn = p->image[CREASE_ROLE_TN];
  guint64 keys[] = { p->input_landmarks[CREASE_ROLE_TN].out, tn->width, tn->height };
  gint64 start = g_get_monotonic_time ();

  if (!stage_stale (&p->topology_stage, keys, 3))
    return TRUE;
  g_clear_pointer (&p->topology, crease_topology_free);
  p->topology = crease_topology_build (p->landmarks[CREASE_ROLE_TN], tn->width, tn->height,
                                       error);
  if (p->topology == NULL)
    {
      stage_invalidate (&p->topology_stage);
      return FALSE;
    }
  stage_produced (p, &p->topology_stage);
  crease_result_add_timing (result, "triangulate", ms_since (start));
  return TRUE;
}

static gboolean
place_mesh (CreasePipeline *p, CreaseRole role, const CreaseLandmarks *landmarks,
            const CreaseImage *image, const guint64 *keys, GError **error)
{
  CreaseMesh *mesh;

  if (!stage_stale (&p->mesh_stage[role], keys, 3))
    return TRUE;
  g_clear_pointer (&p->mesh[role], crease_mesh_free);
  mesh = crease_mesh_place_unchecked (p->topology, landmarks, image->width, image->height,
                                      error);
  if (mesh && !crease_mesh_check (p->topology, mesh, role_names[role], p->folded, error))
    {
      p->folded_role = role;
      g_clear_pointer (&mesh, crease_mesh_free);
    }
  if (mesh == NULL)
    {
      stage_invalidate (&p->mesh_stage[role]);
      return FALSE;
    }
  p->mesh[role] = mesh;
  stage_produced (p, &p->mesh_stage[role]);
  return TRUE;
}

static gboolean
run_meshes (CreasePipeline *p, CreaseResult *result, GError **error)
{
  gint64 start = g_get_monotonic_time ();
  guint64 te_keys[] = { p->topology_stage.out, p->transfer_stage.out, 0 };

  for (int i = 0; i < 3; i++)
    {
      guint64 keys[] = { p->topology_stage.out, p->input_landmarks[i].out,
                         p->input_image[i].out };
      if (!place_mesh (p, i, p->landmarks[i], p->image[i], keys, error))
        return FALSE;
    }
  if (!place_mesh (p, CREASE_ROLE_TE, p->landmarks_te, p->image[CREASE_ROLE_TN], te_keys,
                   error))
    return FALSE;
  crease_result_add_timing (result, "mesh", ms_since (start));
  return TRUE;
}

/* The image in @slot when no result holds it any more, else a new one: an output is
 * rewritten in place only where nobody can see it change, which spares the page faults
 * of fresh full-size buffers on every run of a drag. */
static CreaseImage *
writable (CreaseImage **slot, int width, int height, int channels)
{
  CreaseImage *image = *slot;

  if (image && image->width == width && image->height == height
      && image->channels == channels && g_atomic_ref_count_compare (&image->ref_count, 1))
    return image;
  g_clear_pointer (slot, crease_image_unref);
  *slot = crease_image_new (width, height, channels);
  return *slot;
}

static void
run_warps (CreasePipeline *p, CreaseResult *result)
{
  const CreaseImage *tn = p->image[CREASE_ROLE_TN];
  gint64 start = g_get_monotonic_time ();
  gboolean ran = FALSE;

  for (int i = 0; i < 3; i++)
    {
      guint64 map_keys[] = { p->mesh_stage[i].out, p->mesh_stage[CREASE_ROLE_TE].out };
      guint64 plane_keys[2];

      if (stage_stale (&p->map_stage[i], map_keys, 2))
        {
          if (p->map[i] && p->map[i]->width == tn->width && p->map[i]->height == tn->height)
            crease_warp_map_update (p->map[i], p->topology, p->mesh[i],
                                    p->mesh[CREASE_ROLE_TE]);
          else
            {
              g_clear_pointer (&p->map[i], crease_warp_map_free);
              p->map[i] = crease_warp_map_new (p->topology, p->mesh[i],
                                               p->mesh[CREASE_ROLE_TE], tn->width,
                                               tn->height);
            }
          stage_produced (p, &p->map_stage[i]);
        }
      plane_keys[0] = p->map_stage[i].out;
      plane_keys[1] = p->yuv_stage[i].out;
      if (stage_stale (&p->plane_stage[i], plane_keys, 2))
        {
          CreaseImage *plane = writable (&p->plane[i], tn->width, tn->height,
                                         p->yuv[i]->channels);
          crease_warp_image_into (p->yuv[i], p->map[i], plane);
          stage_produced (p, &p->plane_stage[i]);
          ran = TRUE;
        }
    }
  if (ran)
    crease_result_add_timing (result, "warp", ms_since (start));
}

/* In aligned mode the planes are the images' own Y (and U, V) planes. */
static void
run_aligned_planes (CreasePipeline *p)
{
  for (int i = 0; i < 3; i++)
    {
      guint64 keys[] = { p->yuv_stage[i].out };
      if (!stage_stale (&p->plane_stage[i], keys, 1))
        continue;
      g_clear_pointer (&p->plane[i], crease_image_unref);
      p->plane[i] = crease_image_ref (p->yuv[i]);
      stage_produced (p, &p->plane_stage[i]);
    }
}

static void
run_labels (CreasePipeline *p, CreaseRunFlags flags, CreaseResult *result)
{
  guint64 keys[] = { p->aligned ? 0 : p->map_stage[CREASE_ROLE_SE].out, p->input_labels.out };
  gint64 start = g_get_monotonic_time ();

  /* Held during a drag: only the map moved, the painting did not (see CreaseRunFlags). */
  if ((flags & CREASE_RUN_PREVIEW) && p->labels_te && !p->aligned
      && p->labels_stage.keys[1] == p->input_labels.out
      && p->labels_te->width == p->image[CREASE_ROLE_TN]->width
      && p->labels_te->height == p->image[CREASE_ROLE_TN]->height)
    return;
  if (!stage_stale (&p->labels_stage, keys, 2))
    return;
  g_clear_pointer (&p->labels_te, crease_labels_free);
  if (p->aligned)
    p->labels_te = crease_labels_copy (p->labels);
  else
    p->labels_te = crease_warp_labels (p->labels, p->map[CREASE_ROLE_SE]);
  g_array_set_size (p->bm_pixels, 0);
  for (guint32 i = 0; i < (guint32) p->labels_te->width * p->labels_te->height; i++)
    if (p->labels_te->data[i])
      g_array_append_val (p->bm_pixels, i);
  stage_produced (p, &p->labels_stage);
  crease_result_add_timing (result, "labels", ms_since (start));
}

static gboolean
params_differ (const CreaseParams *a, const CreaseParams *b)
{
  if (a->d0 != b->d0)
    return TRUE;
  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    if (isnan (a->lambda_override[r]) != isnan (b->lambda_override[r])
        || (!isnan (a->lambda_override[r]) && a->lambda_override[r] != b->lambda_override[r]))
      return TRUE;
  return FALSE;
}

static void
run_regions (CreasePipeline *p, const CreaseParams *params, CreaseResult *result)
{
  gsize n = (gsize) p->labels_te->width * p->labels_te->height;
  guint64 dist_keys[] = { p->labels_stage.out };
  guint64 lambda_keys[] = { p->labels_stage.out, p->plane_stage[CREASE_ROLE_SN].out,
                            p->plane_stage[CREASE_ROLE_TN].out };
  guint64 map_keys[2];
  gint64 start = g_get_monotonic_time ();

  if (stage_stale (&p->dist_stage, dist_keys, 1))
    {
      g_free (p->dist);
      p->dist = g_new (float, n);
      crease_distance_transform (p->labels_te, p->dist);
      stage_produced (p, &p->dist_stage);
    }
  if (stage_stale (&p->lambda_stage, lambda_keys, 3))
    {
      g_clear_pointer (&p->lambda_warnings, g_ptr_array_unref);
      p->lambda_warnings = g_ptr_array_new_with_free_func (g_free);
      crease_region_lambdas (p->labels_te, crease_image_plane (p->plane[CREASE_ROLE_SN], 0),
                             crease_image_plane (p->plane[CREASE_ROLE_TN], 0), p->lambda_r,
                             p->lambda_warnings);
      stage_produced (p, &p->lambda_stage);
    }
  map_keys[0] = p->dist_stage.out;
  map_keys[1] = p->lambda_stage.out;
  if (stage_stale (&p->lambda_map_stage, map_keys, 2)
      || params_differ (&p->lambda_params, params))
    {
      for (int r = 0; r < CREASE_MAX_REGIONS; r++)
        p->lambda_used[r] = isnan (params->lambda_override[r]) ? p->lambda_r[r]
                                                               : params->lambda_override[r];
      g_free (p->lambda_map);
      p->lambda_map = g_new (float, n);
      crease_lambda_map (p->labels_te, p->dist, p->lambda_used, params->d0, p->lambda_map);
      p->lambda_params = *params;
      stage_produced (p, &p->lambda_map_stage);
      crease_result_add_timing (result, "regions", ms_since (start));
    }
  copy_warnings (p->lambda_warnings, result->warnings);
  memcpy (result->lambda, p->lambda_used, sizeof result->lambda);
}

static gboolean
run_dawf (CreasePipeline *p, CreaseResult *result, GError **error)
{
  guint64 keys[5];
  gint64 start = g_get_monotonic_time ();

  if (p->solver == NULL || !crease_dawf_solver_matches (p->solver, p->labels_te))
    {
      g_clear_pointer (&p->solver, crease_dawf_solver_free);
      p->solver = crease_dawf_solver_new (p->labels_te, error);
      if (p->solver == NULL)
        return FALSE;
      stage_produced (p, &p->solver_stage);
      crease_result_add_timing (result, "factorise", ms_since (start));
    }
  keys[0] = p->solver_stage.out;
  keys[1] = p->lambda_map_stage.out;
  for (int i = 0; i < 3; i++)
    keys[2 + i] = p->plane_stage[i].out;
  start = g_get_monotonic_time ();
  if (stage_stale (&p->dawf_stage, keys, 5))
    {
      CreaseImage *y = writable (&p->y_dawf, p->labels_te->width, p->labels_te->height, 1);
      if (!crease_dawf_solve (p->solver, crease_image_plane (p->plane[CREASE_ROLE_SN], 0),
                              crease_image_plane (p->plane[CREASE_ROLE_SE], 0),
                              crease_image_plane (p->plane[CREASE_ROLE_TN], 0),
                              p->lambda_map, crease_image_plane (y, 0), error))
        {
          stage_invalidate (&p->dawf_stage);
          return FALSE;
        }
      stage_produced (p, &p->dawf_stage);
      crease_result_add_timing (result, "solve", ms_since (start));
    }
  result->unknowns = crease_dawf_solver_unknowns (p->solver);
  result->components = crease_dawf_solver_components (p->solver);
  return TRUE;
}

static void
run_eri (CreasePipeline *p, const CreaseParams *params, CreaseResult *result)
{
  guint64 keys[] = { p->labels_stage.out, p->plane_stage[0].out, p->plane_stage[1].out,
                     p->plane_stage[2].out };
  gint64 start = g_get_monotonic_time ();

  if (!stage_stale (&p->eri_stage, keys, 4) && p->eri_sigma == params->eri_sigma
      && p->eri_epsilon == params->eri_epsilon)
    return;
  g_clear_pointer (&p->y_eri, crease_image_unref);
  p->y_eri = crease_image_new (p->labels_te->width, p->labels_te->height, 1);
  crease_eri (p->labels_te, crease_image_plane (p->plane[CREASE_ROLE_SN], 0),
              crease_image_plane (p->plane[CREASE_ROLE_SE], 0),
              crease_image_plane (p->plane[CREASE_ROLE_TN], 0), params->eri_sigma,
              params->eri_epsilon, crease_image_plane (p->y_eri, 0));
  p->eri_sigma = params->eri_sigma;
  p->eri_epsilon = params->eri_epsilon;
  stage_produced (p, &p->eri_stage);
  crease_result_add_timing (result, "eri", ms_since (start));
}

static void
run_shared_outputs (CreasePipeline *p)
{
  const CreaseImage *tn = p->plane[CREASE_ROLE_TN];
  gsize n = crease_image_n_pixels (tn);
  guint64 warp_keys[] = { p->plane_stage[CREASE_ROLE_TN].out };
  guint64 d_keys[] = { p->plane_stage[CREASE_ROLE_SN].out, p->plane_stage[CREASE_ROLE_SE].out };

  if (stage_stale (&p->warp_rgb_stage, warp_keys, 1))
    {
      g_autoptr (CreaseImage) tn_y = crease_image_new (tn->width, tn->height, 1);
      memcpy (crease_image_plane (tn_y, 0), crease_image_plane (tn, 0), n * sizeof (float));
      g_clear_pointer (&p->warp_rgb, crease_image_unref);
      p->warp_rgb = crease_image_yuv_to_rgb (tn_y, tn);
      stage_produced (p, &p->warp_rgb_stage);
    }
  if (stage_stale (&p->d_src_stage, d_keys, 2))
    {
      const float *se = crease_image_plane (p->plane[CREASE_ROLE_SE], 0);
      const float *sn = crease_image_plane (p->plane[CREASE_ROLE_SN], 0);
      float *d = crease_image_plane (writable (&p->d_src, tn->width, tn->height, 1), 0);
      for (gsize i = 0; i < n; i++)
        d[i] = se[i] - sn[i];
      stage_produced (p, &p->d_src_stage);
    }
}

/* RGB, D_syn and CorD of one method. Outside BM, Y_te = tn exactly (SPEC eq. 4), so the
 * RGB there is the warp's and D_syn is 0: only BM pixels are computed, and a buffer that
 * already holds this warp outside this BM is not rewritten there. */
static void
run_method_outputs (CreasePipeline *p, int m, const CreaseImage *y, guint64 y_stamp)
{
  const CreaseImage *tn = p->plane[CREASE_ROLE_TN];
  const guint32 *bm = (const guint32 *) p->bm_pixels->data;
  gsize n = crease_image_n_pixels (tn), n_bm = p->bm_pixels->len;
  guint64 keys[] = { y_stamp, p->warp_rgb_stage.out, p->labels_stage.out, p->d_src_stage.out };
  const float *py = crease_image_plane (y, 0), *pt = crease_image_plane (tn, 0);
  CreaseImage *old_rgb = p->out_rgb[m], *old_d_syn = p->out_d_syn[m], *rgb, *d_syn;
  float *d;

  if (!stage_stale (&p->out_stage[m], keys, 4) && old_rgb && old_d_syn)
    return;
  rgb = writable (&p->out_rgb[m], tn->width, tn->height, 3);
  d_syn = writable (&p->out_d_syn[m], tn->width, tn->height, 1);
  d = crease_image_plane (d_syn, 0);
  if (rgb != old_rgb || d_syn != old_d_syn || p->out_warp_stamp[m] != p->warp_rgb_stage.out
      || p->out_labels_stamp[m] != p->labels_stage.out)
    {
      memcpy (rgb->data, p->warp_rgb->data, 3 * n * sizeof (float));
      memset (d, 0, n * sizeof (float));
      p->out_warp_stamp[m] = p->warp_rgb_stage.out;
      p->out_labels_stamp[m] = p->labels_stage.out;
    }
  crease_image_yuv_to_rgb_at (y, tn, bm, n_bm, rgb);
  for (gsize k = 0; k < n_bm; k++)
    d[bm[k]] = py[bm[k]] - pt[bm[k]];
  crease_cord (p->labels_te, crease_image_plane (p->plane[CREASE_ROLE_SN], 0),
               crease_image_plane (p->plane[CREASE_ROLE_SE], 0), pt, py, &p->out_cord[m],
               &p->out_cord0[m]);
  stage_produced (p, &p->out_stage[m]);
}

static void
run_outputs (CreasePipeline *p, CreaseResult *result)
{
  gint64 start = g_get_monotonic_time ();

  run_shared_outputs (p);
  result->warp = crease_image_ref (p->warp_rgb);
  result->d_src = crease_image_ref (p->d_src);
  if (result->methods & CREASE_METHOD_DAWF)
    {
      run_method_outputs (p, 0, p->y_dawf, p->dawf_stage.out);
      result->dawf = crease_image_ref (p->out_rgb[0]);
      result->d_syn_dawf = crease_image_ref (p->out_d_syn[0]);
      result->cord_dawf = p->out_cord[0];
      result->cord0_dawf = p->out_cord0[0];
    }
  if (result->methods & CREASE_METHOD_ERI)
    {
      run_method_outputs (p, 1, p->y_eri, p->eri_stage.out);
      result->eri = crease_image_ref (p->out_rgb[1]);
      result->d_syn_eri = crease_image_ref (p->out_d_syn[1]);
      result->cord_eri = p->out_cord[1];
      result->cord0_eri = p->out_cord0[1];
    }
  result->labels = crease_labels_copy (p->labels_te);
  if (p->landmarks_te && !p->aligned)
    result->landmarks_te = crease_landmarks_copy (p->landmarks_te);
  crease_result_add_timing (result, "compose", ms_since (start));
}

static void
image_only_method (CreasePipeline *p, const CreaseImage *y, CreaseImage **rgb,
                   CreaseCord *cord, CreaseCord *cord0)
{
  const CreaseImage *tn = p->plane[CREASE_ROLE_TN];

  *rgb = crease_image_yuv_to_rgb (y, tn);
  crease_cord (p->labels_te, crease_image_plane (p->plane[CREASE_ROLE_SN], 0),
               crease_image_plane (p->plane[CREASE_ROLE_SE], 0), crease_image_plane (tn, 0),
               crease_image_plane (y, 0), cord, cord0);
}

/* CREASE_RUN_IMAGE_ONLY: each image converted whole, once; nothing kept for a next run. */
static void
run_image_only_outputs (CreasePipeline *p, CreaseMethods asked, CreaseResult *result)
{
  gint64 start = g_get_monotonic_time ();

  if (asked & CREASE_METHOD_WARP)
    {
      run_shared_outputs (p);
      result->warp = crease_image_ref (p->warp_rgb);
    }
  if (result->methods & CREASE_METHOD_DAWF)
    image_only_method (p, p->y_dawf, &result->dawf, &result->cord_dawf, &result->cord0_dawf);
  if (result->methods & CREASE_METHOD_ERI)
    image_only_method (p, p->y_eri, &result->eri, &result->cord_eri, &result->cord0_eri);
  result->labels = crease_labels_copy (p->labels_te);
  if (p->landmarks_te && !p->aligned)
    result->landmarks_te = crease_landmarks_copy (p->landmarks_te);
  crease_result_add_timing (result, "compose", ms_since (start));
}

static gboolean
run_geometry (CreasePipeline *p, CreaseRunFlags flags, CreaseResult *result,
              GCancellable *cancellable, GError **error)
{
  if (p->aligned)
    {
      run_aligned_planes (p);
      run_labels (p, flags, result);
      return TRUE;
    }
  if (!run_transfer (p, result, error) || !run_topology (p, result, error))
    return FALSE;
  if (g_cancellable_set_error_if_cancelled (cancellable, error)
      || !run_meshes (p, result, error))
    return FALSE;
  if (g_cancellable_set_error_if_cancelled (cancellable, error))
    return FALSE;
  run_warps (p, result);
  run_labels (p, flags, result);
  return TRUE;
}

CreaseResult *
crease_pipeline_run (CreasePipeline *p, const CreaseInputs *inputs, CreaseMethods methods,
                     CreaseRunFlags flags, GCancellable *cancellable, GError **error)
{
  g_autoptr (CreaseResult) result = crease_result_new ();

  g_return_val_if_fail (p != NULL && inputs != NULL, NULL);
  g_array_set_size (p->folded, 0);
  if (!check_inputs (inputs, error))
    return NULL;
  note_inputs (p, inputs);
  result->methods = methods | CREASE_METHOD_WARP;
  result->width = p->image[CREASE_ROLE_TN]->width;
  result->height = p->image[CREASE_ROLE_TN]->height;
  run_yuv (p, result);
  if (!run_geometry (p, flags, result, cancellable, error))
    return NULL;
  if (g_cancellable_set_error_if_cancelled (cancellable, error))
    return NULL;
  run_regions (p, &inputs->params, result);
  if ((methods & CREASE_METHOD_DAWF) && !run_dawf (p, result, error))
    return NULL;
  if (g_cancellable_set_error_if_cancelled (cancellable, error))
    return NULL;
  if (methods & CREASE_METHOD_ERI)
    run_eri (p, &inputs->params, result);
  if (flags & CREASE_RUN_IMAGE_ONLY)
    run_image_only_outputs (p, methods, result);
  else
    run_outputs (p, result);
  return g_steal_pointer (&result);
}
