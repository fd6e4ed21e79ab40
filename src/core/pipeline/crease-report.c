/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The JSON and terminal reports of a run: the same keys for the CLI and the editor. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <json-glib/json-glib.h>
#include <math.h>

#include "crease-json.h"
#include "crease-range.h"
#include "crease-report.h"

static void
add_cord (JsonBuilder *builder, const char *key, const CreaseCord *cord)
{
  json_builder_set_member_name (builder, key);
  json_builder_begin_object (builder);
  json_builder_set_member_name (builder, "overall");
  crease_json_add_number (builder, cord ? cord->overall : NAN);
  json_builder_set_member_name (builder, "regions");
  json_builder_begin_object (builder);
  for (int r = 1; cord && r < CREASE_MAX_REGIONS; r++)
    if (cord->present[r])
      {
        char name[8];
        g_snprintf (name, sizeof name, "%d", r);
        json_builder_set_member_name (builder, name);
        crease_json_add_number (builder, cord->region[r]);
      }
  json_builder_end_object (builder);
  json_builder_end_object (builder);
}

/* A CorD that is no number (a cosine of a flat gradient) is never printed as one: the
 * report says why instead, as it does for λ. (transfer full) */
static GPtrArray *
cord_warnings (const CreaseResult *result, const CreaseCord *cord)
{
  GPtrArray *out = g_ptr_array_new_with_free_func (g_free);

  if (cord == NULL)
    return out;
  if (!isfinite (cord->overall))
    g_ptr_array_add (out, g_strdup (_("CorD is undefined: the source pair's difference or the "
                                      "result's has no contrast over the painted regions")));
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    {
      if (!cord->present[r] || isfinite (cord->region[r]))
        continue;
      if (result->lambda[r] == 0)
        g_ptr_array_add (out, g_strdup_printf (_("region %d has no contrast in the target "
                                                 "neutral (λ = 0): nothing is mapped there, "
                                                 "and its CorD is undefined"), r));
      else
        g_ptr_array_add (out, g_strdup_printf (_("region %d has no contrast in the source "
                                                 "pair's difference or in the result's: its "
                                                 "CorD is undefined"), r));
    }
  return out;
}

/* "%.4f" of @v, or "undefined" for a NaN. (transfer full) */
static char *
cord_text (double v)
{
  return isfinite (v) ? g_strdup_printf ("%.4f", v) : g_strdup (_("undefined"));
}

static void
method_cords (const CreaseResult *result, CreaseMethods method, const CreaseCord **cord,
              const CreaseCord **cord0)
{
  CreaseImage *rgb;

  crease_result_method (result, method, &rgb, NULL, cord, cord0);
  if (rgb == NULL)
    *cord = *cord0 = NULL;
}

/* The regions present in the result's map, for lambda's keys (and VTC's c_r). */
static void
add_per_region (JsonBuilder *builder, const CreaseResult *result, const char *key,
                const double *values)
{
  gsize counts[CREASE_MAX_REGIONS] = { 0 };

  if (result->labels)
    crease_labels_histogram (result->labels, counts);
  json_builder_set_member_name (builder, key);
  json_builder_begin_object (builder);
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (counts[r] > 0)
      {
        char name[8];
        g_snprintf (name, sizeof name, "%d", r);
        json_builder_set_member_name (builder, name);
        crease_json_add_number (builder, values[r]);
      }
  json_builder_end_object (builder);
}

/* doc/algorithm.md §5: eq. 6's lambda_r before the range bound, and each region's range and
 * share of pixels outside it (DaWF only). */
static void
add_range (JsonBuilder *builder, const CreaseResult *result)
{
  const CreaseRanges *range = &result->range;

  json_builder_set_member_name (builder, "lambda_unbounded");
  json_builder_begin_object (builder);
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (range->present[r])
      {
        char name[8];
        g_snprintf (name, sizeof name, "%d", r);
        crease_json_set_number (builder, name, result->lambda_unbounded[r]);
      }
  json_builder_end_object (builder);
  json_builder_set_member_name (builder, "range");
  json_builder_begin_object (builder);
  for (int r = 1; r < CREASE_MAX_REGIONS; r++)
    if (range->present[r])
      {
        char name[8];
        g_snprintf (name, sizeof name, "%d", r);
        json_builder_set_member_name (builder, name);
        json_builder_begin_object (builder);
        crease_json_set_number (builder, "low", range->lo[r]);
        crease_json_set_number (builder, "high", range->hi[r]);
        crease_json_set_number (builder, "outside", result->outside[r]);
        crease_json_set_number (builder, "outside_unbounded", result->outside_unbounded[r]);
        crease_json_set_number (builder, "lowered", result->lowered[r]);
        json_builder_end_object (builder);
      }
  json_builder_end_object (builder);
}

static void
add_timings (JsonBuilder *builder, const CreaseResult *result)
{
  json_builder_set_member_name (builder, "timings_ms");
  json_builder_begin_object (builder);
  for (guint i = 0; i < result->timings->len; i++)
    {
      const CreaseTiming *t = &g_array_index (result->timings, CreaseTiming, i);
      crease_json_set_number (builder, t->stage, t->ms);
    }
  crease_json_set_number (builder, "total", crease_result_total_ms (result));
  json_builder_end_object (builder);
}

/* doc/algorithm.md §9: every repair, and the quality of the meshes used. */
static void
add_geometry (JsonBuilder *builder, const CreaseResult *result)
{
  json_builder_set_member_name (builder, "repairs");
  json_builder_begin_array (builder);
  for (guint i = 0; result->repairs && i < result->repairs->len; i++)
    {
      const CreaseRepair *r = &g_array_index (result->repairs, CreaseRepair, i);

      json_builder_begin_object (builder);
      json_builder_set_member_name (builder, "image");
      json_builder_add_string_value (builder, crease_repair_image_key (r->image));
      json_builder_set_member_name (builder, "part");
      json_builder_add_string_value (builder, crease_part_name (r->part));
      json_builder_set_member_name (builder, "landmarks");
      json_builder_begin_array (builder);
      for (int k = 0; k < r->n_landmarks; k++)
        json_builder_add_int_value (builder, r->landmarks[k]);
      json_builder_end_array (builder);
      json_builder_set_member_name (builder, "moved_px");
      crease_json_add_number (builder, r->moved_px);
      json_builder_set_member_name (builder, "moved_iod");
      crease_json_add_number (builder, r->moved_iod);
      json_builder_end_object (builder);
    }
  json_builder_end_array (builder);
  json_builder_set_member_name (builder, "mesh");
  json_builder_begin_object (builder);
  json_builder_set_member_name (builder, "inverted");
  json_builder_add_int_value (builder, result->mesh_inverted);
  json_builder_set_member_name (builder, "min_angle_deg");
  crease_json_add_number (builder, result->mesh_min_angle_deg);
  json_builder_end_object (builder);
  json_builder_set_member_name (builder, "lip_line");
  json_builder_begin_object (builder);
  json_builder_set_member_name (builder, "kink_deg");
  crease_json_add_number (builder, result->lip_line.kink_deg);
  json_builder_set_member_name (builder, "kink_near");
  if (result->lip_line.kink_near < 0)
    json_builder_add_null_value (builder);
  else
    json_builder_add_int_value (builder, result->lip_line.kink_near);
  json_builder_set_member_name (builder, "turn_deg");
  crease_json_add_number (builder, result->lip_line.turn_deg);
  json_builder_end_object (builder);
}

/* V_te, 0-based pixel coordinates on the result; null in aligned mode (no landmarks). */
static void
add_landmarks (JsonBuilder *builder, const CreaseResult *result)
{
  json_builder_set_member_name (builder, "landmarks");
  json_builder_begin_object (builder);
  json_builder_set_member_name (builder, "result");
  if (result->landmarks_te == NULL)
    json_builder_add_null_value (builder);
  else
    {
      json_builder_begin_array (builder);
      for (int i = 0; i < result->landmarks_te->n; i++)
        {
          json_builder_begin_array (builder);
          crease_json_add_number (builder, result->landmarks_te->points[i].x);
          crease_json_add_number (builder, result->landmarks_te->points[i].y);
          json_builder_end_array (builder);
        }
      json_builder_end_array (builder);
    }
  json_builder_end_object (builder);
}

/* The switches beyond the paper, as applied (doc/algorithm.md §10). */
static void
add_switches (JsonBuilder *builder, const CreaseResult *result)
{
  gsize mouth = 0;

  json_builder_set_member_name (builder, "switches");
  json_builder_begin_object (builder);
  json_builder_set_member_name (builder, "mouth");
  json_builder_add_string_value (builder, crease_mouth_mode_name (result->mouth));
  json_builder_set_member_name (builder, "align_source");
  json_builder_add_string_value (builder, crease_align_mode_name (result->align_source));
  json_builder_set_member_name (builder, "colour");
  json_builder_add_string_value (builder, crease_colour_mode_name (result->colour));
  json_builder_set_member_name (builder, "detail");
  json_builder_add_string_value (builder, crease_detail_mode_name (result->detail));
  json_builder_end_object (builder);
  for (gsize i = 0; result->mouth_mask
                    && i < (gsize) result->mouth_mask->width * result->mouth_mask->height; i++)
    mouth += result->mouth_mask->data[i] != 0;
  json_builder_set_member_name (builder, "mouth_filled_px");
  json_builder_add_int_value (builder, mouth);
  crease_json_set_number (builder, "mouth_gain", result->mouth_gain);
  crease_json_set_number (builder, "mouth_colour", result->mouth_colour);
  crease_json_set_number (builder, "mouth_source_colour", result->mouth_source_colour);
}

static void
add_ints (JsonBuilder *builder, const char *name, const int *values, int n)
{
  json_builder_set_member_name (builder, name);
  json_builder_begin_array (builder);
  for (int i = 0; i < n; i++)
    json_builder_add_int_value (builder, values[i]);
  json_builder_end_array (builder);
}

/* "size" is the output's (F_tn's); "face_box" the te grid in it, [x, y, width, height]:
 * the pixels the run worked on. A result made by hand without a frame is its own. */
static void
add_size (JsonBuilder *builder, const CreaseResult *result)
{
  gboolean framed = result->frame_width > 0;
  int size[] = { framed ? result->frame_width : result->width,
                 framed ? result->frame_height : result->height };
  int box[] = { result->frame_x, result->frame_y, result->width, result->height };

  add_ints (builder, "size", size, 2);
  add_ints (builder, "face_box", box, 4);
}

void
crease_report_add_members (JsonBuilder *builder, const CreaseResult *result,
                           CreaseMethods method)
{
  const CreaseCord *cord, *cord0;

  g_return_if_fail (result != NULL);
  method_cords (result, method, &cord, &cord0);
  json_builder_set_member_name (builder, "method");
  json_builder_add_string_value (builder, crease_method_name (method));
  /* How V_te was made; aligned mode has no geometry. */
  json_builder_set_member_name (builder, "geometry");
  if (result->landmarks_te == NULL)
    json_builder_add_null_value (builder);
  else
    json_builder_add_string_value (builder, crease_geometry_name (result->geometry));
  json_builder_set_member_name (builder, "intensity");
  crease_json_add_number (builder, result->intensity);
  add_cord (builder, "cord", cord);
  add_cord (builder, "cord0", cord0);
  /* Against the detail mapped: only where it is not D_src itself. */
  if (cord && result->detail == CREASE_DETAIL_FOLDS)
    add_cord (builder, "cord_mapped", crease_result_cord_mapped (result, method));
  add_per_region (builder, result, "lambda", result->lambda);
  if (method == CREASE_METHOD_DAWF && result->dawf)
    add_range (builder, result);
  if (method == CREASE_METHOD_VTC)
    add_per_region (builder, result, "vtc_gain", result->vtc_gain);
  json_builder_set_member_name (builder, "unknowns");
  json_builder_add_int_value (builder, method == CREASE_METHOD_DAWF ? result->unknowns : 0);
  add_size (builder, result);
  add_timings (builder, result);
  add_landmarks (builder, result);
  add_switches (builder, result);
  json_builder_set_member_name (builder, "warnings");
  json_builder_begin_array (builder);
  for (guint i = 0; i < result->warnings->len; i++)
    json_builder_add_string_value (builder, g_ptr_array_index (result->warnings, i));
  {
    g_autoptr (GPtrArray) more = cord_warnings (result, cord);

    for (guint i = 0; i < more->len; i++)
      json_builder_add_string_value (builder, g_ptr_array_index (more, i));
  }
  json_builder_end_array (builder);
  add_geometry (builder, result);
}

char *
crease_report_to_json (const CreaseResult *result, CreaseMethods method)
{
  g_autoptr (JsonBuilder) builder = json_builder_new ();

  g_return_val_if_fail (result != NULL, NULL);
  json_builder_begin_object (builder);
  crease_report_add_members (builder, result, method);
  json_builder_end_object (builder);
  return crease_json_to_data (builder, NULL);
}

char *
crease_report_to_text (const CreaseResult *result, CreaseMethods method)
{
  GString *text = g_string_new (NULL);
  const CreaseCord *cord, *cord0;

  method_cords (result, method, &cord, &cord0);
  if (result->frame_width > 0)
    g_string_append_printf (text, "method %s, %d×%d, face box %d×%d at (%d, %d)",
                            crease_method_name (method), result->frame_width, result->frame_height,
                            result->width, result->height, result->frame_x, result->frame_y);
  else
    g_string_append_printf (text, "method %s, %d×%d", crease_method_name (method), result->width,
                            result->height);
  if (result->intensity != 1.0)
    g_string_append_printf (text, ", intensity %g", result->intensity);
  if (method == CREASE_METHOD_DAWF)
    g_string_append_printf (text, ", %" G_GSIZE_FORMAT " unknowns in %d components",
                            result->unknowns, result->components);
  g_string_append_printf (text, ", %.1f ms\n", crease_result_total_ms (result));
  if (cord)
    {
      g_autofree char *all = cord_text (cord->overall), *all0 = cord_text (cord0->overall);
      const CreaseCord *mapped = result->detail == CREASE_DETAIL_FOLDS
                                 ? crease_result_cord_mapped (result, method) : NULL;

      g_string_append_printf (text, "CorD %s  CorD0 %s", all, all0);
      if (mapped)
        {
          g_autofree char *m = cord_text (mapped->overall);
          g_string_append_printf (text, "  CorD of the folds mapped %s", m);
        }
      g_string_append_c (text, '\n');
      for (int r = 1; r < CREASE_MAX_REGIONS; r++)
        if (cord->present[r])
        {
          g_autofree char *c = cord_text (cord->region[r]);
          g_autofree char *c0 = cord_text (cord0->region[r]);

          g_string_append_printf (text, "  region %d: CorD %s  CorD0 %s", r, c, c0);
          if (mapped)
            {
              g_autofree char *m = cord_text (mapped->region[r]);
              g_string_append_printf (text, "  folds %s", m);
            }
          g_string_append_printf (text, "  λ %.3f", result->lambda[r]);
          if (method == CREASE_METHOD_DAWF && result->lambda[r] != result->lambda_unbounded[r])
            g_string_append_printf (text, " (unbounded %.3f, bounded to the target's range)",
                                    result->lambda_unbounded[r]);
          if (method == CREASE_METHOD_DAWF && result->lowered[r] > 0)
            g_string_append_printf (text, " (lowered by more than %g %% on %.1f %% of it, where "
                                    "it left the target's range)",
                                    100.0 * (1.0 - CREASE_RANGE_LOWERED),
                                    100.0 * result->lowered[r]);
          g_string_append_c (text, '\n');
        }
    }
  if (result->landmarks_used[CREASE_ROLE_TN])
    {
      g_autofree char *summary = crease_repairs_summary (result->repairs);
      g_string_append_printf (text, "%s\n", summary);
    }
  for (guint i = 0; i < result->warnings->len; i++)
    g_string_append_printf (text, "warning: %s\n",
                            (const char *) g_ptr_array_index (result->warnings, i));
  {
    g_autoptr (GPtrArray) more = cord_warnings (result, cord);

    for (guint i = 0; i < more->len; i++)
      g_string_append_printf (text, "warning: %s\n", (const char *) g_ptr_array_index (more, i));
  }
  return g_string_free (text, FALSE);
}
