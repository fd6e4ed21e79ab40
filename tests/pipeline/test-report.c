/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The JSON report: every key of the CLI's contract, with its value, NaN as null. */
#include "config.h"

#include <json-glib/json-glib.h>
#include <math.h>
#include <string.h>

#include "crease-range.h"
#include "crease-report.h"
#include "test-util.h"

static CreaseResult *
make_result (void)
{
  CreaseResult *r = crease_result_new ();

  r->width = 4;
  r->height = 3;
  r->labels = crease_labels_new (4, 3);
  r->labels->data[1] = 1;
  r->labels->data[6] = 3;
  r->dawf = crease_image_new (4, 3, 3);
  r->methods = CREASE_METHOD_DAWF;
  r->unknowns = 2;
  r->lambda[1] = 1.25;
  r->lambda[3] = 0.5;
  r->cord_dawf.overall = 0.97;
  r->cord_dawf.present[1] = r->cord_dawf.present[3] = TRUE;
  r->cord_dawf.region[1] = 0.99;
  r->cord_dawf.region[3] = NAN;
  r->cord0_dawf.overall = 0.8;
  r->cord0_dawf.present[1] = r->cord0_dawf.present[3] = TRUE;
  r->cord0_dawf.region[1] = 0.7;
  r->cord0_dawf.region[3] = -0.25;
  crease_result_add_timing (r, "solve", 2.0);
  crease_result_add_timing (r, "warp", 3.0);
  crease_result_add_timing (r, "solve", 0.5);
  g_ptr_array_add (r->warnings, g_strdup ("region 3 has no contrast"));
  return r;
}

static void
test_json (void)
{
  g_autoptr (CreaseResult) r = make_result ();
  g_autofree char *json = crease_report_to_json (r, CREASE_METHOD_DAWF);
  g_autoptr (JsonParser) parser = json_parser_new ();
  g_autoptr (GError) error = NULL;
  JsonObject *o, *cord, *regions, *timings;
  JsonArray *size, *warnings;

  assert_strict_json (json, "the report");
  json_parser_load_from_data (parser, json, -1, &error);
  g_assert_no_error (error);
  o = json_node_get_object (json_parser_get_root (parser));
  g_assert_cmpstr (json_object_get_string_member (o, "method"), ==, "dawf");
  cord = json_object_get_object_member (o, "cord");
  g_assert_cmpfloat (json_object_get_double_member (cord, "overall"), ==, 0.97);
  regions = json_object_get_object_member (cord, "regions");
  g_assert_cmpuint (json_object_get_size (regions), ==, 2);
  g_assert_cmpfloat (json_object_get_double_member (regions, "1"), ==, 0.99);
  g_assert_true (JSON_NODE_HOLDS_NULL (json_object_get_member (regions, "3")));
  regions = json_object_get_object_member (json_object_get_object_member (o, "cord0"),
                                           "regions");
  g_assert_cmpfloat (json_object_get_double_member (regions, "3"), ==, -0.25);
  g_assert_cmpfloat (json_object_get_double_member (
                       json_object_get_object_member (o, "lambda"), "1"), ==, 1.25);
  g_assert_cmpfloat (json_object_get_double_member (
                       json_object_get_object_member (o, "lambda"), "3"), ==, 0.5);
  g_assert_false (json_object_has_member (json_object_get_object_member (o, "lambda"), "2"));
  g_assert_cmpint (json_object_get_int_member (o, "unknowns"), ==, 2);
  size = json_object_get_array_member (o, "size");
  g_assert_cmpint (json_array_get_int_element (size, 0), ==, 4);
  g_assert_cmpint (json_array_get_int_element (size, 1), ==, 3);
  timings = json_object_get_object_member (o, "timings_ms");
  g_assert_cmpfloat (json_object_get_double_member (timings, "solve"), ==, 2.5);
  g_assert_cmpfloat (json_object_get_double_member (timings, "warp"), ==, 3.0);
  g_assert_cmpfloat (json_object_get_double_member (timings, "total"), ==, 5.5);
  warnings = json_object_get_array_member (o, "warnings");
  /* region 3's CorD is no number: a warning says why, after the run's own */
  g_assert_cmpuint (json_array_get_length (warnings), ==, 2);
  g_assert_cmpstr (json_array_get_string_element (warnings, 0), ==, "region 3 has no contrast");
  g_assert_nonnull (strstr (json_array_get_string_element (warnings, 1), "region 3"));
  g_assert_nonnull (strstr (json_array_get_string_element (warnings, 1), "undefined"));
}

/* ERI was not run: its CorD is null, not a stale number. */
static void
test_method_not_run (void)
{
  g_autoptr (CreaseResult) r = make_result ();
  g_autofree char *json = crease_report_to_json (r, CREASE_METHOD_ERI);
  g_autoptr (JsonParser) parser = json_parser_new ();
  JsonObject *o;

  g_assert_true (json_parser_load_from_data (parser, json, -1, NULL));
  o = json_node_get_object (json_parser_get_root (parser));
  g_assert_cmpstr (json_object_get_string_member (o, "method"), ==, "eri");
  g_assert_true (JSON_NODE_HOLDS_NULL (json_object_get_member (
                   json_object_get_object_member (o, "cord"), "overall")));
}

static void
test_text (void)
{
  g_autoptr (CreaseResult) r = make_result ();
  g_autofree char *text = crease_report_to_text (r, CREASE_METHOD_DAWF);

  g_assert_nonnull (strstr (text, "CorD 0.9700"));
  g_assert_nonnull (strstr (text, "warning: region 3 has no contrast"));
  /* a NaN is never printed */
  g_assert_null (strstr (text, "nan"));
  g_assert_nonnull (strstr (text, "region 3: CorD undefined"));
}

/* The share of a region the dip lowered, and by how much a pixel counts: the constant's. */
static void
test_text_lowered (void)
{
  g_autoptr (CreaseResult) r = make_result ();
  g_autofree char *text = NULL;
  g_autofree char *want = g_strdup_printf ("region 1: CorD 0.9900  CorD0 0.7000  λ 1.250 "
                                           "(lowered by more than %g %% on 25.0 %% of it,",
                                           100.0 * (1.0 - CREASE_RANGE_LOWERED));

  r->lambda_unbounded[1] = r->lambda[1];
  r->lowered[1] = 0.25;
  text = crease_report_to_text (r, CREASE_METHOD_DAWF);
  g_test_message ("%s", text);
  g_assert_nonnull (strstr (text, want));
}

int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/report/json", test_json);
  g_test_add_func ("/report/method-not-run", test_method_not_run);
  g_test_add_func ("/report/text", test_text);
  g_test_add_func ("/report/text-lowered", test_text_lowered);
  return g_test_run ();
}
