/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The values that cross the pipeline: roles, parameters, inputs (photos loaded or cut to
 * their face boxes) and results. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <math.h>
#include <string.h>

#include "crease-error.h"
#include "crease-facebox.h"
#include "crease-file.h"
#include "crease-lip-refine.h"
#include "crease-parallel.h"
#include "crease-pipeline.h"
#include "crease-repair.h"

const char *const crease_role_names[CREASE_N_ROLES] = {
  "source neutral", "source expression", "target neutral", "result",
};

const char *
crease_role_name (CreaseRole role)
{
  g_return_val_if_fail (role < CREASE_N_ROLES, "?");
  return crease_role_names[role];
}

const CreaseMethods crease_mappings[CREASE_N_MAPPINGS] = {
  CREASE_METHOD_ERI, CREASE_METHOD_VTC, CREASE_METHOD_MD, CREASE_METHOD_DAWF,
};

int
crease_mapping_index (CreaseMethods method)
{
  for (int k = 0; k < CREASE_N_MAPPINGS; k++)
    if (crease_mappings[k] == method)
      return k;
  return -1;
}

static const struct {
  CreaseMethods method;
  const char *name, *label;
} method_names[] = {
  { CREASE_METHOD_DAWF, "dawf", "DaWF" },
  { CREASE_METHOD_ERI, "eri", "ERI" },
  { CREASE_METHOD_VTC, "vtc", "VTC" },
  { CREASE_METHOD_MD, "md", "MD" },
  { CREASE_METHOD_WARP, "warp", "warp" },
};

const char *
crease_method_name (CreaseMethods method)
{
  for (gsize i = 0; i < G_N_ELEMENTS (method_names); i++)
    if (method_names[i].method == method)
      return method_names[i].name;
  return "warp";
}

const char *
crease_method_label (CreaseMethods method)
{
  for (gsize i = 0; i < G_N_ELEMENTS (method_names); i++)
    if (method_names[i].method == method)
      return method_names[i].label;
  return "warp";
}

gboolean
crease_method_parse (const char *name, CreaseMethods *method)
{
  for (gsize i = 0; name && i < G_N_ELEMENTS (method_names); i++)
    if (g_str_equal (method_names[i].name, name))
      {
        *method = method_names[i].method;
        return TRUE;
      }
  return FALSE;
}

static const char *const mouth_names[] = { "auto", "target", "source" };
static const char *const align_names[] = { "auto", "off", "on" };
static const char *const colour_names[] = { "auto", "luma", "keep-chroma" };
static const char *const detail_names[] = { "auto", "all", "folds" };

static const char *const geometry_names[] = { "dawf", "tent", "motion" };
static const char *const geometry_labels[] = { "DaWF", "Tent", "Motion" };

const char *
crease_geometry_name (CreaseGeometry geometry)
{
  return geometry <= CREASE_GEOMETRY_MOTION ? geometry_names[geometry] : "?";
}

const char *
crease_geometry_label (CreaseGeometry geometry)
{
  return geometry <= CREASE_GEOMETRY_MOTION ? geometry_labels[geometry] : "?";
}

gboolean
crease_geometry_parse (const char *name, CreaseGeometry *geometry)
{
  for (int i = 0; name && i < (int) G_N_ELEMENTS (geometry_names); i++)
    if (g_str_equal (geometry_names[i], name))
      {
        *geometry = i;
        return TRUE;
      }
  return FALSE;
}

static int
mode_parse (const char *const *names, const char *name)
{
  for (int i = 1; i < 3; i++)
    if (name && g_str_equal (names[i], name))
      return i;
  return -1;
}

const char *
crease_mouth_mode_name (CreaseMouthMode mode)
{
  return mode <= CREASE_MOUTH_SOURCE ? mouth_names[mode] : "?";
}

const char *
crease_align_mode_name (CreaseAlignMode mode)
{
  return mode <= CREASE_ALIGN_ON ? align_names[mode] : "?";
}

const char *
crease_colour_mode_name (CreaseColourMode mode)
{
  return mode <= CREASE_COLOUR_KEEP_CHROMA ? colour_names[mode] : "?";
}

const char *
crease_detail_mode_name (CreaseDetailMode mode)
{
  return mode <= CREASE_DETAIL_FOLDS ? detail_names[mode] : "?";
}

gboolean
crease_mouth_mode_parse (const char *name, CreaseMouthMode *mode)
{
  int i = mode_parse (mouth_names, name);
  if (i > 0)
    *mode = i;
  return i > 0;
}

gboolean
crease_align_mode_parse (const char *name, CreaseAlignMode *mode)
{
  int i = mode_parse (align_names, name);
  if (i > 0)
    *mode = i;
  return i > 0;
}

gboolean
crease_colour_mode_parse (const char *name, CreaseColourMode *mode)
{
  int i = mode_parse (colour_names, name);
  if (i > 0)
    *mode = i;
  return i > 0;
}

gboolean
crease_detail_mode_parse (const char *name, CreaseDetailMode *mode)
{
  int i = mode_parse (detail_names, name);
  if (i > 0)
    *mode = i;
  return i > 0;
}

void
crease_params_init (CreaseParams *params)
{
  params->mouth = CREASE_MOUTH_AUTO;
  params->align_source = CREASE_ALIGN_AUTO;
  params->colour = CREASE_COLOUR_AUTO;
  params->detail = CREASE_DETAIL_AUTO;
  params->geometry = CREASE_GEOMETRY_MOTION;
  params->d0 = 5.0;
  params->eri_sigma = 1.0;
  params->eri_epsilon = 1.0;
  params->md_gain = 1.0;
  params->md_width = 1.0;
  params->intensity = 1.0;
  for (int r = 0; r < CREASE_MAX_REGIONS; r++)
    params->lambda_override[r] = NAN;
}

void
crease_param_range (CreaseParam param, double *min, double *max)
{
  static const double range[][2] = {
    [CREASE_PARAM_D0] = { 0.0, CREASE_D0_MAX },
    [CREASE_PARAM_ERI_SIGMA] = { 0.0, CREASE_ERI_SIGMA_MAX },
    [CREASE_PARAM_ERI_EPSILON] = { CREASE_ERI_EPSILON_MIN, CREASE_ERI_EPSILON_MAX },
    [CREASE_PARAM_LAMBDA] = { 0.0, CREASE_LAMBDA_MAX },
    [CREASE_PARAM_MD_GAIN] = { 0.0, CREASE_LAMBDA_MAX },
    [CREASE_PARAM_MD_WIDTH] = { CREASE_MD_WIDTH_MIN, CREASE_MD_WIDTH_MAX },
    [CREASE_PARAM_INTENSITY] = { 0.0, CREASE_INTENSITY_MAX },
  };

  g_return_if_fail (param <= CREASE_PARAM_INTENSITY);
  *min = range[param][0];
  *max = range[param][1];
}

static void
param_range_error (CreaseParam param, const char *name, const char *shown, GError **error)
{
  double min, max;

  crease_param_range (param, &min, &max);
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
               _("%s is %s: it must be a finite number from %g to %g"), name, shown, min, max);
}

gboolean
crease_param_check (CreaseParam param, double value, const char *name, GError **error)
{
  char shown[G_ASCII_DTOSTR_BUF_SIZE];
  double min, max;

  crease_param_range (param, &min, &max);
  if (value >= min && value <= max)   /* also refuses NaN */
    return TRUE;
  /* The shortest form that reads back as the value: 10000.000000000002 is not shown as
   * 10000, which would look inside the range. */
  if (isfinite (value))
    for (int digits = 6; digits <= 17; digits++)
      {
        char format[8];

        g_snprintf (format, sizeof format, "%%.%dg", digits);
        g_ascii_formatd (shown, sizeof shown, format, value);
        if (g_ascii_strtod (shown, NULL) == value)
          break;
      }
  else
    g_strlcpy (shown, isnan (value) ? "not a number" : "infinite", sizeof shown);
  param_range_error (param, name, shown, error);
  return FALSE;
}

gboolean
crease_parse_number (const char *text, double *value)
{
  gboolean digit = FALSE;
  char *end = NULL;
  double v;

  if (text == NULL || *text == '\0')
    return FALSE;
  for (const char *p = text; *p; p++)
    {
      if (g_ascii_isdigit (*p))
        digit = TRUE;
      else if (!strchr ("+-.eE", *p))
        return FALSE;
    }
  if (!digit)
    return FALSE;
  v = g_ascii_strtod (text, &end);
  if (end == text || *end != '\0' || !isfinite (v))
    return FALSE;
  *value = v;
  return TRUE;
}

gboolean
crease_param_parse (CreaseParam param, const char *text, const char *name, double *value,
                    GError **error)
{
  double v;

  if (!crease_parse_number (text, &v))
    {
      g_autofree char *shown = g_strndup (text, 40);
      g_autofree char *valid = g_utf8_make_valid (shown, -1);

      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   _("%s “%s%s” is not a finite decimal number (write e.g. 1.5 or 2e-3)"), name,
                   valid, strlen (text) > 40 ? "…" : "");
      return FALSE;
    }
  if (!crease_param_check (param, v, name, NULL))
    {
      g_autofree char *shown = g_strdup_printf ("“%.40s%s”", text, strlen (text) > 40 ? "…" : "");

      param_range_error (param, name, shown, error);
      return FALSE;
    }
  *value = v;
  return TRUE;
}

gboolean
crease_params_check (const CreaseParams *params, GError **error)
{
  if (!crease_param_check (CREASE_PARAM_D0, params->d0, "d0", error)
      || !crease_param_check (CREASE_PARAM_ERI_SIGMA, params->eri_sigma, "The ERI σ", error)
      || !crease_param_check (CREASE_PARAM_ERI_EPSILON, params->eri_epsilon, "The ERI ε",
                              error)
      || !crease_param_check (CREASE_PARAM_MD_GAIN, params->md_gain, "The MD λ_k", error)
      || !crease_param_check (CREASE_PARAM_MD_WIDTH, params->md_width, "The MD w_db", error)
      || !crease_param_check (CREASE_PARAM_INTENSITY, params->intensity, "The intensity",
                              error))
    return FALSE;
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (!isnan (params->lambda_override[r]))
      {
        g_autofree char *name = g_strdup_printf ("The λ of region %d", r);

        if (!crease_param_check (CREASE_PARAM_LAMBDA, params->lambda_override[r], name,
                                 error))
          return FALSE;
      }
  return TRUE;
}

static guint64 last_stamp;
G_LOCK_DEFINE_STATIC (last_stamp);

guint64
crease_labels_stamp_new (void)
{
  guint64 stamp;

  G_LOCK (last_stamp);
  stamp = ++last_stamp;
  G_UNLOCK (last_stamp);
  return stamp;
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
  g_clear_pointer (&result->target, crease_image_unref);
  g_clear_pointer (&result->labels, crease_labels_free);
  g_clear_pointer (&result->mouth_mask, crease_labels_free);
  g_clear_pointer (&result->warp, crease_image_unref);
  g_clear_pointer (&result->dawf, crease_image_unref);
  g_clear_pointer (&result->eri, crease_image_unref);
  g_clear_pointer (&result->d_src, crease_image_unref);
  g_clear_pointer (&result->d_syn_dawf, crease_image_unref);
  g_clear_pointer (&result->d_syn_eri, crease_image_unref);
  g_clear_pointer (&result->vtc, crease_image_unref);
  g_clear_pointer (&result->md, crease_image_unref);
  g_clear_pointer (&result->d_syn_vtc, crease_image_unref);
  g_clear_pointer (&result->d_syn_md, crease_image_unref);
  g_clear_pointer (&result->timings, g_array_unref);
  g_clear_pointer (&result->warnings, g_ptr_array_unref);
  g_clear_pointer (&result->repairs, g_array_unref);
  for (int i = 0; i < 3; i++)
    g_clear_pointer (&result->landmarks_used[i], crease_landmarks_free);
  g_free (result);
}

static CreaseImage *
ref_image (CreaseImage *image)
{
  return image ? crease_image_ref (image) : NULL;
}

static CreaseLandmarks *
copy_landmarks (const CreaseLandmarks *landmarks)
{
  return landmarks ? crease_landmarks_copy (landmarks) : NULL;
}

CreaseResult *
crease_result_share (const CreaseResult *result)
{
  CreaseResult *copy;

  g_return_val_if_fail (result != NULL, NULL);

  copy = g_new (CreaseResult, 1);
  *copy = *result;
  copy->target = ref_image (result->target);
  copy->warp = ref_image (result->warp);
  copy->dawf = ref_image (result->dawf);
  copy->eri = ref_image (result->eri);
  copy->vtc = ref_image (result->vtc);
  copy->md = ref_image (result->md);
  copy->d_src = ref_image (result->d_src);
  copy->d_syn_dawf = ref_image (result->d_syn_dawf);
  copy->d_syn_eri = ref_image (result->d_syn_eri);
  copy->d_syn_vtc = ref_image (result->d_syn_vtc);
  copy->d_syn_md = ref_image (result->d_syn_md);
  copy->labels = result->labels ? crease_labels_ref (result->labels) : NULL;
  copy->mouth_mask = result->mouth_mask ? crease_labels_ref (result->mouth_mask) : NULL;
  copy->landmarks_te = copy_landmarks (result->landmarks_te);
  for (int i = 0; i < 3; i++)
    copy->landmarks_used[i] = copy_landmarks (result->landmarks_used[i]);
  copy->timings = result->timings ? g_array_ref (result->timings) : NULL;
  copy->warnings = result->warnings ? g_ptr_array_ref (result->warnings) : NULL;
  copy->repairs = result->repairs ? g_array_ref (result->repairs) : NULL;
  return copy;
}

CreaseImage *
crease_result_paste (const CreaseResult *result, const CreaseImage *image)
{
  g_return_val_if_fail (result != NULL && result->target != NULL && image != NULL, NULL);
  g_return_val_if_fail (image->width == result->width && image->height == result->height, NULL);

  return crease_image_paste (result->target, image, result->frame_x, result->frame_y);
}

CreaseLabels *
crease_result_paste_labels (const CreaseResult *result)
{
  CreaseLabels *out;

  g_return_val_if_fail (result != NULL && result->labels != NULL, NULL);

  out = crease_labels_new (result->frame_width, result->frame_height);
  for (int y = 0; y < result->labels->height; y++)
    memcpy (out->data + (gsize) (result->frame_y + y) * out->width + result->frame_x,
            result->labels->data + (gsize) y * result->labels->width, result->labels->width);
  return out;
}

gboolean
crease_result_save (const CreaseResult *result, const CreaseImage *image, const char *path,
                    GError **error)
{
  g_return_val_if_fail (result != NULL && result->target != NULL && image != NULL, FALSE);
  g_return_val_if_fail (image->width == result->width && image->height == result->height,
                        FALSE);

  if (result->frame_x == 0 && result->frame_y == 0 && result->width == result->frame_width
      && result->height == result->frame_height)
    return crease_image_save (image, path, error);
  return crease_image_save_pasted (result->target, image, result->frame_x, result->frame_y,
                                   path, error);
}

GBytes *
crease_result_encode_drafted (const CreaseResult *result, const CreaseImage *image,
                              const char *path, CreasePngDraft *draft, GError **error)
{
  g_return_val_if_fail (result != NULL && result->target != NULL && image != NULL, NULL);
  g_return_val_if_fail (image->width == result->width && image->height == result->height,
                        NULL);

  if (result->frame_x == 0 && result->frame_y == 0 && result->width == result->frame_width
      && result->height == result->frame_height)
    return crease_image_encode (image, path, error);
  return crease_image_encode_pasted_drafted (result->target, image, result->frame_x,
                                             result->frame_y, path, draft, error);
}

GBytes *
crease_result_encode_from (const CreaseResult *result, const CreaseImage *image,
                           const char *path, const char *target_path, CreasePngDraft *draft,
                           GError **error)
{
  gboolean is_png = TRUE;

  g_return_val_if_fail (result != NULL && result->target != NULL && image != NULL, NULL);
  g_return_val_if_fail (path != NULL, NULL);

  if (target_path != NULL && crease_image_check_save_name (path, &is_png, NULL) && !is_png
      && crease_image_file_is_jpeg (target_path))
    return crease_image_encode_pasted_jpeg (target_path, result->target, image,
                                            result->frame_x, result->frame_y, error);
  return crease_result_encode_drafted (result, image, path, draft, error);
}

gboolean
crease_result_save_from (const CreaseResult *result, const CreaseImage *image,
                         const char *path, const char *target_path, GError **error)
{
  g_autoptr (GBytes) bytes = NULL;
  gsize len = 0;
  const void *data;

  if (target_path == NULL)
    return crease_result_save (result, image, path, error);
  bytes = crease_result_encode_from (result, image, path, target_path, NULL, error);
  if (bytes == NULL)
    return FALSE;
  data = g_bytes_get_data (bytes, &len);
  return crease_file_write (path, data, len, error);
}

GBytes *
crease_result_encode (const CreaseResult *result, const CreaseImage *image, const char *path,
                      GError **error)
{
  return crease_result_encode_drafted (result, image, path, NULL, error);
}

static void
timing_clear (gpointer data)
{
  g_free (((CreaseTiming *) data)->stage);
}

void
crease_result_method (const CreaseResult *result, CreaseMethods method, CreaseImage **rgb,
                      CreaseImage **d_syn, const CreaseCord **cord, const CreaseCord **cord0)
{
  CreaseImage *const images[][2] = {
    { result->dawf, result->d_syn_dawf }, { result->eri, result->d_syn_eri },
    { result->vtc, result->d_syn_vtc }, { result->md, result->d_syn_md },
  };
  const CreaseCord *const cords[][2] = {
    { &result->cord_dawf, &result->cord0_dawf }, { &result->cord_eri, &result->cord0_eri },
    { &result->cord_vtc, &result->cord0_vtc }, { &result->cord_md, &result->cord0_md },
  };
  int k = method == CREASE_METHOD_DAWF ? 0 : method == CREASE_METHOD_ERI ? 1
          : method == CREASE_METHOD_VTC ? 2 : method == CREASE_METHOD_MD ? 3 : -1;

  if (rgb)
    *rgb = k < 0 ? NULL : images[k][0];
  if (d_syn)
    *d_syn = k < 0 ? NULL : images[k][1];
  if (cord)
    *cord = k < 0 ? NULL : cords[k][0];
  if (cord0)
    *cord0 = k < 0 ? NULL : cords[k][1];
}

const CreaseCord *
crease_result_cord_mapped (const CreaseResult *result, CreaseMethods method)
{
  switch (method)
    {
    case CREASE_METHOD_DAWF:
      return &result->cord_mapped_dawf;
    case CREASE_METHOD_ERI:
      return &result->cord_mapped_eri;
    case CREASE_METHOD_VTC:
      return &result->cord_mapped_vtc;
    case CREASE_METHOD_MD:
      return &result->cord_mapped_md;
    default:
      return NULL;
    }
}

CreaseResult *
crease_result_new (void)
{
  CreaseResult *result = g_new0 (CreaseResult, 1);

  result->timings = g_array_new (FALSE, TRUE, sizeof (CreaseTiming));
  g_array_set_clear_func (result->timings, timing_clear);
  result->warnings = g_ptr_array_new_with_free_func (g_free);
  result->repairs = g_array_new (FALSE, FALSE, sizeof (CreaseRepair));
  result->mesh_min_angle_deg = NAN;
  result->lip_line.kink_deg = result->lip_line.turn_deg = NAN;
  result->lip_line.kink_near = -1;
  result->intensity = 1.0;
  result->mouth_gain = NAN;
  result->mouth_colour = NAN;
  result->mouth_source_colour = NAN;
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


CreasePngDraft *
crease_result_draft_start (const CreaseInputs *inputs, const char *path)
{
  const CreaseImage *tn;
  const CreaseLandmarks *l;
  gboolean is_png = FALSE;
  double x0, y0, x1, y1;

  g_return_val_if_fail (inputs != NULL && path != NULL, NULL);

  tn = inputs->image[CREASE_ROLE_TN];
  l = inputs->landmarks[CREASE_ROLE_TN];
  if (tn == NULL || tn->channels != 3 || l == NULL || l->n == 0
      || !crease_image_check_save_name (path, &is_png, NULL) || !is_png)
    return NULL;
  crease_points_bounds (l->points, l->n, &x0, &y0, &x1, &y1);
  return crease_png_draft_start (tn, (int) floor (y0), (int) ceil (y1) + 1);
}

/* The face boxes crease_inputs_crop_sources() cuts from source photos of @size[i] (width,
 * height); FALSE when the pipeline would not take these inputs as they are (it then says
 * why, so they are left whole for it to report on) or in aligned mode. */
static gboolean
source_boxes (const CreaseInputs *in, const int size[2][2], CreaseRect box[2])
{
  g_autoptr (CreaseLandmarks) sn = NULL, se = NULL;
  CreaseRect bounds = { 0, 0, 0, 0 };
  CreaseLandmarks *repaired[2];

  if (crease_inputs_aligned (in) || in->labels == NULL
      || in->landmarks[0] == NULL || in->landmarks[1] == NULL
      || in->labels->width != size[CREASE_ROLE_SE][0]
      || in->labels->height != size[CREASE_ROLE_SE][1])
    return FALSE;
  /* The boxes come from the repaired landmarks, as in the pipeline (doc/algorithm.md §1). */
  repaired[0] = sn = crease_landmarks_copy (in->landmarks[0]);
  repaired[1] = se = crease_landmarks_copy (in->landmarks[1]);
  for (int i = 0; i < 2; i++)
    {
      if (!crease_lips_repair_all (repaired[i], in->image[i], repaired[CREASE_ROLE_SN],
                                   size[i][0], size[i][1], (CreaseRepairImage) i, NULL, NULL))
        return FALSE;
    }
  crease_labels_bounds (in->labels, &bounds);
  for (int i = 0; i < 2; i++)
    box[i] = crease_source_box (repaired[i], repaired[CREASE_ROLE_SE], &bounds, size[i][0],
                                size[i][1]);
  return TRUE;
}

/* The sources' landmarks and the region map moved into the boxes the images now are. */
static void
move_into_boxes (CreaseInputs *inputs, const CreaseRect box[2])
{
  CreaseLabels *labels = crease_labels_crop (inputs->labels, &box[CREASE_ROLE_SE]);

  for (int i = 0; i < 2; i++)
    {
      CreaseLandmarks *local = crease_landmarks_to_box (inputs->landmarks[i], &box[i]);

      crease_landmarks_free (inputs->landmarks[i]);
      inputs->landmarks[i] = local;
    }
  crease_labels_free (inputs->labels);
  inputs->labels = labels;
  inputs->labels_stamp = 0;
}

void
crease_inputs_crop_sources (CreaseInputs *inputs)
{
  CreaseRect box[2];
  int size[2][2];

  g_return_if_fail (inputs != NULL);

  for (int i = 0; i < 2; i++)
    {
      if (inputs->image[i] == NULL || !crease_image_is_compact (inputs->image[i]))
        return;
      size[i][0] = inputs->image[i]->width;
      size[i][1] = inputs->image[i]->height;
    }
  if (!source_boxes (inputs, size, box))
    return;
  for (int i = 0; i < 2; i++)
    {
      CreaseImage *crop = crease_image_crop_compact (inputs->image[i], &box[i]);

      crease_image_unref (inputs->image[i]);
      inputs->image[i] = crop;
    }
  move_into_boxes (inputs, box);
}

/* One photo opened, then decoded in its box (or whole), on a thread of its own. */
typedef struct {
  const char *path;
  CreasePhoto *photo;
  CreaseRect box;
  gboolean whole;
  CreaseImage *image;
  GError *error;
} PhotoJob;

static void
open_job (guint index, guint n, gpointer data)
{
  PhotoJob *job = (PhotoJob *) data + index;

  job->photo = crease_photo_open (job->path, &job->error);
}

static void
decode_job (guint index, guint n, gpointer data)
{
  PhotoJob *job = (PhotoJob *) data + index;

  if (job->photo != NULL)
    job->image = crease_photo_decode (job->photo, job->whole ? NULL : &job->box, &job->error);
  g_clear_pointer (&job->photo, crease_photo_free);
}

/* The first error in role order, as crease_image_load_compact() on each would give: the
 * photos before one that failed to open are decoded (whole) to learn their own errors. */
static gboolean
first_error (PhotoJob jobs[3], GError **error)
{
  int failed = 0;

  while (failed < 3 && jobs[failed].error == NULL)
    failed++;
  for (int i = 0; failed < 3 && i < failed; i++)
    decode_job (i, 3, jobs);
  for (int i = 0; i < 3; i++)
    if (jobs[i].error != NULL)
      {
        g_propagate_error (error, g_steal_pointer (&jobs[i].error));
        return FALSE;
      }
  return TRUE;
}

gboolean
crease_inputs_load_photos (CreaseInputs *inputs, const char *const paths[3], GError **error)
{
  PhotoJob jobs[3] = { { 0 } };
  CreaseRect box[2];
  int size[3][2];
  gboolean ok, cut;

  g_return_val_if_fail (inputs != NULL && paths != NULL, FALSE);

  for (int i = 0; i < 3; i++)
    jobs[i] = (PhotoJob) { .path = paths[i], .whole = TRUE };
  crease_parallel_for (3, open_job, jobs);
  ok = first_error (jobs, error);
  for (int i = 0; ok && i < 3; i++)
    crease_photo_size (jobs[i].photo, &size[i][0], &size[i][1]);
  cut = ok && source_boxes (inputs, (const int (*)[2]) size, box);
  for (int i = 0; cut && i < 2; i++)
    {
      jobs[i].box = box[i];
      jobs[i].whole = FALSE;
    }
  /* The target is decoded whole: the result is pasted into it. */
  if (ok)
    crease_parallel_for (3, decode_job, jobs);
  ok = ok && first_error (jobs, error);
  for (int i = 0; i < 3; i++)
    {
      g_clear_pointer (&jobs[i].photo, crease_photo_free);
      g_clear_error (&jobs[i].error);
      if (ok)
        inputs->image[i] = jobs[i].image;
      else
        g_clear_pointer (&jobs[i].image, crease_image_unref);
    }
  if (ok && cut)
    move_into_boxes (inputs, box);
  return ok;
}
