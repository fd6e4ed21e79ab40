/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Tests of broken .crease project files: each loads what it can and names every problem,
 * or is refused with a message that says what is wrong. */
#include "config.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gdk-pixbuf/gdk-pixbuf.h>
#include <glib/gstdio.h>
#include <json-glib/json-glib.h>

#include "crease-error.h"
#include "crease-file.h"
#include "crease-project.h"
#include "project-util.h"
#include "test-util.h"

static void
write_text (const char *path, const char *text)
{
  g_autoptr (GError) error = NULL;

  g_assert_true (g_file_set_contents (path, text, -1, &error));
  g_assert_no_error (error);
}

/* The project at @path as compact JSON (no spaces, one line), so that edits can name the
 * text they change whatever the writer's layout. */
static char *
read_compact (const char *path)
{
  g_autoptr (JsonParser) parser = json_parser_new ();
  g_autoptr (GError) error = NULL;

  json_parser_load_from_file (parser, path, &error);
  g_assert_no_error (error);
  return json_to_string (json_parser_get_root (parser), FALSE);
}

static char *
replace (const char *text, const char *old, const char *new)
{
  const char *at = strstr (text, old);

  g_assert_nonnull (at);
  return g_strdup_printf ("%.*s%s%s", (int) (at - text), text, new, at + strlen (old));
}

/* The listing of @dir with sizes and modification times: loading must not change it. */
static char *
snapshot (const char *dir)
{
  GString *s = g_string_new (NULL);
  g_autoptr (GPtrArray) names = g_ptr_array_new_with_free_func (g_free);
  GDir *d = g_dir_open (dir, 0, NULL);
  const char *name;

  while ((name = g_dir_read_name (d)) != NULL)
    g_ptr_array_add (names, g_strdup (name));
  g_dir_close (d);
  g_ptr_array_sort (names, compare_names);
  for (guint k = 0; k < names->len; k++)
    {
      g_autofree char *path = g_build_filename (dir, names->pdata[k], NULL);
      GStatBuf st;

      g_assert_cmpint (g_stat (path, &st), ==, 0);
      g_string_append_printf (s, "%s %ld %ld\n", (char *) names->pdata[k], (long) st.st_size,
                              (long) st.st_mtime);
    }
  return g_string_free (s, FALSE);
}

static void
expect_fatal (const char *path, const char *text, int code, const char *needle)
{
  g_autoptr (GPtrArray) problems = problems_new ();
  g_autoptr (GError) error = NULL;
  g_autoptr (CreaseProject) p = NULL;

  if (text != NULL)
    write_text (path, text);
  p = crease_project_load (path, problems, &error);
  g_assert_null (p);
  g_assert_error (error, CREASE_ERROR, code);
  g_test_message ("fatal: %s", error->message);
  g_assert_nonnull (strstr (error->message, path));
  if (needle != NULL)
    g_assert_nonnull (strstr (error->message, needle));
  g_assert_cmpuint (problems->len, ==, 0);
}

static void
test_fatal (void)
{
  Tree t;
  g_autofree char *missing = NULL, *before = NULL, *after = NULL, *dir = NULL;

  tree_init (&t);
  dir = g_path_get_dirname (t.project);
  missing = g_build_filename (t.root, "none.crease", NULL);
  expect_fatal (missing, NULL, CREASE_ERROR_IO, NULL);
  expect_fatal (t.project, "{ \"format\": 1, this is not JSON", CREASE_ERROR_FORMAT, "JSON");
  expect_fatal (t.project, "", CREASE_ERROR_FORMAT, "empty");
  expect_fatal (t.project, "[1, 2]", CREASE_ERROR_FORMAT, NULL);
  expect_fatal (t.project, "{ \"images\": {} }", CREASE_ERROR_FORMAT, "format");
  expect_fatal (t.project, "{ \"format\": \"1\" }", CREASE_ERROR_FORMAT, "format");
  expect_fatal (t.project, "{ \"format\": 1.5 }", CREASE_ERROR_FORMAT, "format");
  expect_fatal (t.project, "{ \"format\": 0 }", CREASE_ERROR_FORMAT, "format");
  /* a NUL would cut a name: "tn.jpg\u0000.png" opened tn.jpg */
  {
    g_autofree char *nul = g_build_filename (t.root, "nul.crease", NULL);
    g_autoptr (GPtrArray) problems = problems_new ();
    g_autoptr (CreaseProject) p = NULL;
    g_autoptr (GError) error = NULL;

    expect_fatal (nul, "{ \"format\": 1, \"images\": { \"target-neutral\": "
                  "\"tn.jpg\\u0000.png\" } }", CREASE_ERROR_FORMAT, "NUL character");
    expect_fatal (nul, "{ \"format\": 1, \"regions\": { \"names\": { \"1\": "
                  "\"a\\u0000b\" } } }", CREASE_ERROR_FORMAT, "NUL character");
    /* an escaped backslash before "u0000" is no NUL */
    write_text (nul, "{ \"format\": 1, \"regions\": { \"names\": { \"1\": "
                "\"a\\\\u0000\" } } }");
    p = crease_project_load (nul, problems, &error);
    g_assert_no_error (error);
    g_assert_cmpstr (p->region_name[1], ==, "a\\u0000");
  }
  /* one byte over 256 MiB is not shown as the limit itself */
  {
    g_autofree char *big = g_build_filename (t.root, "big.crease", NULL);
    FILE *f = fopen (big, "wb");

    g_assert_nonnull (f);
    g_assert_cmpint (ftruncate (fileno (f), CREASE_MAX_PROJECT_BYTES + 1), ==, 0);
    fclose (f);
    expect_fatal (big, NULL, CREASE_ERROR_TOO_LARGE,
                  "it is 268435457 bytes, over the limit of 268435456 bytes (256.0");
  }
  before = snapshot (dir);
  expect_fatal (t.project, NULL, CREASE_ERROR_FORMAT, NULL);
  write_text (t.project, "{ \"format\": 2, \"images\": {} }");
  before = (g_free (before), snapshot (dir));
  expect_fatal (t.project, NULL, CREASE_ERROR_UNSUPPORTED, "format 2");
  after = snapshot (dir);
  g_assert_cmpstr (before, ==, after);
  tree_clear (&t);
}

/* Saves the full project, breaks its text with @old -> @new, loads it: it must come back
 * with @n_problems problems, the first of @code mentioning @needle; the rest as saved. */
static CreaseProject *
load_broken_from (const Tree *t, CreaseProject *p_in, const char *old, const char *new,
                  guint n_problems, int code, const char *needle)
{
  g_autoptr (CreaseProject) p = p_in;
  g_autoptr (GPtrArray) problems = problems_new ();
  g_autoptr (GError) error = NULL;
  g_autofree char *text = NULL, *broken = NULL, *dir = g_path_get_dirname (t->project);
  g_autofree char *before = NULL, *after = NULL, *kept = NULL;
  CreaseProject *q;

  save_ok (p, t->project);
  text = read_compact (t->project);
  broken = replace (text, old, new);
  write_text (t->project, broken);
  before = snapshot (dir);
  q = crease_project_load (t->project, problems, &error);
  after = snapshot (dir);
  g_assert_cmpstr (before, ==, after);
  kept = read_text (t->project);
  g_assert_cmpstr (kept, ==, broken);
  g_assert_no_error (error);
  g_assert_nonnull (q);
  print_problems (problems);
  g_assert_cmpuint (problems->len, ==, n_problems);
  g_assert_error (PROBLEM (problems, 0), CREASE_ERROR, code);
  g_assert_nonnull (strstr (PROBLEM (problems, 0)->message, t->project));
  g_assert_nonnull (strstr (PROBLEM (problems, 0)->message, needle));
  return q;
}

static CreaseProject *
load_broken (const Tree *t, const char *old, const char *new, guint n_problems,
             int code, const char *needle)
{
  return load_broken_from (t, full_project (t), old, new, n_problems, code, needle);
}

/* The same for a project with a source sequence, which must keep its other parts. */
static CreaseProject *
load_broken_sequence (const Tree *t, const char *old, const char *new, int code,
                      const char *needle)
{
  g_autoptr (CreaseProject) p = sequence_project (t);
  CreaseProject *q = load_broken_from (t, sequence_project (t), old, new, 1, code, needle);

  for (int r = 0; r < 3; r++)
    assert_same_landmarks (q->landmarks[r], p->landmarks[r]);
  g_assert_true (crease_labels_equal (q->labels, p->labels));
  assert_same_params (&q->params, &p->params);
  g_assert_cmpstr (q->image_path[2], ==, p->image_path[2]);
  return q;
}

static void
test_bad_sequence (void)
{
  static const char *const frames[] = { "0", "-2", "1.5", "\"2\"", "null", "true", "10001",
                                        "1e999", "[2]" };
  Tree t;
  g_autoptr (CreaseProject) p = NULL;
  CreaseProject *q;

  tree_init (&t);
  p = sequence_project (&t);
  for (guint k = 0; k < G_N_ELEMENTS (frames); k++)
    {
      g_autofree char *bad = g_strdup_printf ("\"neutral_frame\":%s", frames[k]);

      q = load_broken_sequence (&t, "\"neutral_frame\":2", bad, CREASE_ERROR_FORMAT,
                                "“neutral_frame” is missing or not a whole number");
      /* The path and the other frame are kept; the broken one is frame 1. */
      g_assert_cmpstr (q->sequence_path, ==, p->sequence_path);
      g_assert_cmpint (q->sequence_neutral, ==, 0);
      g_assert_cmpint (q->sequence_key, ==, 2);
      crease_project_free (q);
    }
  q = load_broken_sequence (&t, "\"key_frame\":3", "\"key\":3", CREASE_ERROR_FORMAT,
                            "“key_frame”");
  g_assert_cmpint (q->sequence_neutral, ==, 1);
  g_assert_cmpint (q->sequence_key, ==, 0);
  crease_project_free (q);
  q = load_broken_sequence (&t, "\"path\":\"clip\"", "\"path\":7", CREASE_ERROR_FORMAT,
                            "no “path”");
  g_assert_null (q->sequence_path);
  crease_project_free (q);
  q = load_broken_sequence (&t, "\"path\":\"clip\"", "\"path\":\"\"", CREASE_ERROR_FORMAT,
                            "no “path”");
  g_assert_null (q->sequence_path);
  crease_project_free (q);
  q = load_broken_sequence (&t, "\"sequence\":{", "\"sequence\":7,\"x\":{",
                            CREASE_ERROR_FORMAT, "“sequence” is not an object");
  g_assert_null (q->sequence_path);
  crease_project_free (q);
  /* A folder no longer there: its path is kept, to say what to look for. */
  q = load_broken_sequence (&t, "\"path\":\"clip\"", "\"path\":\"gone\"", CREASE_ERROR_IO,
                            "no longer at");
  g_assert_true (g_str_has_suffix (q->sequence_path, "/gone"));
  g_assert_cmpint (q->sequence_neutral, ==, 1);
  crease_project_free (q);
  tree_clear (&t);
}

static void
test_missing_sections (void)
{
  Tree t;
  g_autoptr (CreaseProject) p = NULL, q = NULL;

  tree_init (&t);
  p = full_project (&t);

  q = load_broken (&t, "\"landmarks\":", "\"landmarks-gone\":", 1, CREASE_ERROR_FORMAT,
                   "landmarks");
  for (int r = 0; r < 3; r++)
    {
      g_assert_null (q->landmarks[r]);
      g_assert_cmpstr (q->image_path[r], ==, p->image_path[r]);
    }
  g_assert_true (crease_labels_equal (q->labels, p->labels));
  g_assert_cmpstr (q->region_name[2], ==, p->region_name[2]);
  assert_same_params (&q->params, &p->params);
  g_clear_pointer (&q, crease_project_free);

  q = load_broken (&t, "\"images\":", "\"pictures\":", 1, CREASE_ERROR_FORMAT, "images");
  for (int r = 0; r < 3; r++)
    {
      g_assert_null (q->image_path[r]);
      assert_same_landmarks (q->landmarks[r], p->landmarks[r]);
    }
  g_clear_pointer (&q, crease_project_free);

  q = load_broken (&t, "\"parameters\":{", "\"parameters\": 3, \"x\": {", 1,
                   CREASE_ERROR_FORMAT, "parameters");
  g_assert_cmpfloat (q->params.d0, ==, 5);
  g_assert_true (isnan (q->params.lambda_override[1]));
  g_assert_true (crease_labels_equal (q->labels, p->labels));
  g_clear_pointer (&q, crease_project_free);

  q = load_broken (&t, "\"target-neutral\":\"../common/c.png\"",
                   "\"target-neutrals\": \"../common/c.png\"", 1, CREASE_ERROR_FORMAT,
                   "target-neutral");
  g_assert_null (q->image_path[2]);
  g_assert_cmpstr (q->image_path[1], ==, p->image_path[1]);
  tree_clear (&t);
}

static void
test_bad_landmarks (void)
{
  Tree t;
  g_autoptr (CreaseProject) p = NULL, q = NULL;

  tree_init (&t);
  p = full_project (&t);
  q = load_broken (&t, "[7.125,9.5]", "[7.125, null]", 1, CREASE_ERROR_FORMAT,
                   "target neutral landmark 0");
  g_assert_null (q->landmarks[2]);
  assert_same_landmarks (q->landmarks[0], p->landmarks[0]);
  assert_same_landmarks (q->landmarks[1], p->landmarks[1]);
  g_clear_pointer (&q, crease_project_free);

  q = load_broken (&t, "[7.125,9.5]", "[7.125, 1e999]", 1, CREASE_ERROR_FORMAT, "finite");
  g_assert_null (q->landmarks[2]);
  g_clear_pointer (&q, crease_project_free);

  /* Finite but beyond any photo: it could not be saved back as the same number. */
  q = load_broken (&t, "[7.125,9.5]", "[7.125, 1e308]", 1, CREASE_ERROR_FORMAT,
                   "beyond any photo");
  g_assert_null (q->landmarks[2]);
  assert_same_landmarks (q->landmarks[0], p->landmarks[0]);
  g_clear_pointer (&q, crease_project_free);

  q = load_broken (&t, "\"source-expression\":[", "\"source-expression\": [[1, 2], ", 1,
                   CREASE_ERROR_FORMAT, "80 source expression landmarks");
  g_assert_null (q->landmarks[1]);
  assert_same_landmarks (q->landmarks[2], p->landmarks[2]);
  g_clear_pointer (&q, crease_project_free);

  q = load_broken (&t, "[7.125,9.5]", "[7.125, 9.5, 3]", 1, CREASE_ERROR_FORMAT,
                   "target neutral landmark 0");
  g_assert_null (q->landmarks[2]);
  tree_clear (&t);
}

/* The optional "hand_placed" marks: a list of the wrong length, a value not true or
 * false, a section not an object, each a problem that leaves the marks out and keeps
 * the landmarks; a project without marks has no such section. */
static void
test_bad_hand (void)
{
  static const struct { const char *old, *new, *needle; } cases[] = {
    { "\"hand_placed\":{\"source-expression\":[false,", "\"hand_placed\":{\"source-expression\":[",
      "not a list of 79 true/false values" },
    { "\"hand_placed\":{\"source-expression\":[false,", "\"hand_placed\":{\"source-expression\":[0,",
      "source expression mark 0 in “hand_placed” is not true or false" },
    { "\"hand_placed\":{\"source-expression\":[false,", "\"hand_placed\":{\"source-expression\":[null,",
      "is not true or false" },
    { "\"hand_placed\":{\"source-expression\":", "\"hand_placed\":{\"source-expression\":{\"a\":1},\"b\":",
      "not a list of 79" },
    { "\"hand_placed\":{", "\"hand_placed\":[],\"old\":{", "“hand_placed” is not an object" },
  };
  Tree t;
  g_autoptr (CreaseProject) p = NULL, q = NULL;
  g_autofree char *text = NULL;

  tree_init (&t);
  p = full_project (&t);
  g_assert_true (crease_landmarks_is_hand (p->landmarks[1], 57));
  for (guint k = 0; k < G_N_ELEMENTS (cases); k++)
    {
      q = load_broken (&t, cases[k].old, cases[k].new, 1, CREASE_ERROR_FORMAT, cases[k].needle);
      g_assert_nonnull (q->landmarks[1]);
      g_assert_false (crease_landmarks_any_hand (q->landmarks[1]));
      g_assert_cmpfloat (q->landmarks[1]->points[57].x, ==, p->landmarks[1]->points[57].x);
      assert_same_landmarks (q->landmarks[0], p->landmarks[0]);
      g_clear_pointer (&q, crease_project_free);
    }
  /* Marks of landmarks left out go with them, no second problem. */
  q = load_broken (&t, "\"source-expression\":[[", "\"source-expression\":[[1,2],[", 1,
                   CREASE_ERROR_FORMAT, "80 source expression landmarks");
  g_assert_null (q->landmarks[1]);
  g_clear_pointer (&q, crease_project_free);
  crease_landmarks_clear_hand (p->landmarks[1]);
  save_ok (p, t.project);
  text = read_compact (t.project);
  g_assert_null (strstr (text, "hand_placed"));
  tree_clear (&t);
}

static void
test_bad_regions (void)
{
  Tree t;
  g_autoptr (CreaseProject) p = NULL, q = NULL;
  g_autoptr (GdkPixbuf) colour = gdk_pixbuf_new (GDK_COLORSPACE_RGB, FALSE, 8, W, H);
  g_autofree char *png = NULL, *b64 = NULL, *map = NULL;
  gsize len;

  tree_init (&t);
  p = full_project (&t);
  q = load_broken (&t, "\"map\":\"iVBOR", "\"map\": \"AAAAiVBOR", 1, CREASE_ERROR_FORMAT,
                   "region map");
  g_assert_null (q->labels);
  g_assert_cmpstr (q->region_name[1], ==, p->region_name[1]);
  assert_same_landmarks (q->landmarks[1], p->landmarks[1]);
  g_clear_pointer (&q, crease_project_free);

  /* a colour PNG is not a region map */
  gdk_pixbuf_fill (colour, 0x01020300);
  g_assert_true (gdk_pixbuf_save_to_buffer (colour, &png, &len, "png", NULL, NULL));
  b64 = g_base64_encode ((guchar *) png, len);
  map = g_strdup_printf ("\"map\": \"%s\", \"old\": \"", b64);
  q = load_broken (&t, "\"map\":\"", map, 1, CREASE_ERROR_FORMAT, "grey");
  g_assert_null (q->labels);
  g_clear_pointer (&q, crease_project_free);

  /* an embedded PNG without its end chunk, named in a sentence that reads */
  {
    g_autofree char *cut = g_base64_encode ((guchar *) png, len - 12);
    g_autofree char *cut_map = g_strdup_printf ("\"map\": \"%s\", \"old\": \"", cut);

    q = load_broken (&t, "\"map\":\"", cut_map, 1, CREASE_ERROR_FORMAT,
                     "the region map cannot be read (its PNG data is cut short)");
    g_assert_null (q->labels);
    g_clear_pointer (&q, crease_project_free);
  }

  q = load_broken (&t, "\"map\":\"", "\"map\": 12, \"old\": \"", 1, CREASE_ERROR_FORMAT,
                   "region map");
  g_assert_null (q->labels);
  g_clear_pointer (&q, crease_project_free);

  q = load_broken (&t, "\"names\":{", "\"names\": {\"9\": \"nine\", \"x\": \"?\", \"3\": 4,",
                   3, CREASE_ERROR_FORMAT, "“9”");
  g_assert_null (q->region_name[3]);
  g_assert_cmpstr (q->region_name[1], ==, p->region_name[1]);
  g_assert_cmpstr (q->region_name[8], ==, "");
  g_assert_true (crease_labels_equal (q->labels, p->labels));
  tree_clear (&t);
}

static void
test_bad_parameters (void)
{
  Tree t;
  g_autoptr (CreaseProject) p = NULL, q = NULL;

  tree_init (&t);
  p = full_project (&t);
  q = load_broken (&t, "\"d0\":3.25", "\"d0\": -1", 1, CREASE_ERROR_FORMAT, "d0");
  g_assert_cmpfloat (q->params.d0, ==, 5);
  g_assert_cmpfloat (q->params.eri_epsilon, ==, 1e-5);
  g_assert_cmpfloat (q->params.lambda_override[255], ==, 2);
  g_clear_pointer (&q, crease_project_free);

  q = load_broken (&t, "\"d0\":3.25,", "", 1, CREASE_ERROR_FORMAT, "d0");
  g_assert_cmpfloat (q->params.d0, ==, 5);
  g_assert_cmpfloat (q->params.eri_sigma, ==, 0);
  g_clear_pointer (&q, crease_project_free);

  q = load_broken (&t, "\"eri_epsilon\":1.0000000000000001e-05", "\"eri_epsilon\": 0", 1,
                   CREASE_ERROR_FORMAT,
                   "eri_epsilon");
  g_assert_cmpfloat (q->params.eri_epsilon, ==, 1);
  g_clear_pointer (&q, crease_project_free);

  /* The intensity: the same rule (doc/algorithm.md §15). */
  q = load_broken (&t, "\"intensity\":0.75", "\"intensity\": 1.6", 1, CREASE_ERROR_FORMAT,
                   "intensity");
  g_assert_cmpfloat (q->params.intensity, ==, 1);
  g_assert_cmpfloat (q->params.md_width, ==, 0.25);
  g_clear_pointer (&q, crease_project_free);

  /* MD's parameters: the same rule (doc/algorithm.md §14). */
  q = load_broken (&t, "\"md_width\":0.25", "\"md_width\": 0.001", 1, CREASE_ERROR_FORMAT,
                   "md_width");
  g_assert_cmpfloat (q->params.md_width, ==, 1);
  g_assert_cmpfloat (q->params.md_gain, ==, 2.5);
  g_clear_pointer (&q, crease_project_free);
  q = load_broken (&t, "\"md_gain\":2.5", "\"md_gain\": \"2\"", 1, CREASE_ERROR_FORMAT,
                   "md_gain");
  g_assert_cmpfloat (q->params.md_gain, ==, 1);
  g_clear_pointer (&q, crease_project_free);
  /* A project saved before MD has neither: its defaults, and no problem. */
  {
    g_autoptr (GPtrArray) problems = problems_new ();
    g_autoptr (GError) error = NULL;
    g_autofree char *text = NULL, *old = NULL;

    save_ok (p, t.project);
    text = read_compact (t.project);
    old = replace (text, "\"md_gain\":2.5,\"md_width\":0.25,", "");
    write_text (t.project, old);
    q = crease_project_load (t.project, problems, &error);
    g_assert_no_error (error);
    g_assert_cmpuint (problems->len, ==, 0);
    g_assert_cmpfloat (q->params.md_gain, ==, 1);
    g_assert_cmpfloat (q->params.md_width, ==, 1);
    g_clear_pointer (&q, crease_project_free);
  }

  q = load_broken (&t, "\"lambda\":{", "\"lambda\": {\"0\": 1, \"256\": 2, \"4\": \"x\", \"5\": -1,",
                   4, CREASE_ERROR_FORMAT, "“0”");
  g_assert_true (isnan (q->params.lambda_override[4]));
  g_assert_true (isnan (q->params.lambda_override[5]));
  g_assert_cmpfloat (q->params.lambda_override[1], ==, 0.5);
  g_clear_pointer (&q, crease_project_free);

  /* The switches: a name not known, or not a string, is the default (AUTO) and a problem;
   * the others load as saved. */
  q = load_broken (&t, "\"mouth\":\"target\"", "\"mouth\":\"teeth\"", 1, CREASE_ERROR_FORMAT,
                   "mouth");
  g_assert_cmpint (q->params.mouth, ==, CREASE_MOUTH_AUTO);
  g_assert_cmpint (q->params.colour, ==, CREASE_COLOUR_LUMA);
  g_clear_pointer (&q, crease_project_free);
  q = load_broken (&t, "\"colour\":\"luma\"", "\"colour\":3,\"align_source\":\"off\"", 1,
                   CREASE_ERROR_FORMAT, "colour");
  g_assert_cmpint (q->params.colour, ==, CREASE_COLOUR_AUTO);
  g_assert_cmpint (q->params.align_source, ==, CREASE_ALIGN_OFF);
  g_assert_cmpint (q->params.mouth, ==, CREASE_MOUTH_TARGET);
  g_clear_pointer (&q, crease_project_free);
  q = load_broken (&t, "\"detail\":\"folds\"", "\"detail\":\"pores\"", 1, CREASE_ERROR_FORMAT,
                   "detail");
  g_assert_cmpint (q->params.detail, ==, CREASE_DETAIL_AUTO);
  g_assert_cmpint (q->params.colour, ==, CREASE_COLOUR_LUMA);
  g_clear_pointer (&q, crease_project_free);
  /* The geometry: only "dawf", "motion" and "tent", exactly. */
  q = load_broken (&t, "\"geometry\":\"tent\"", "\"geometry\":\"Tent\"", 1,
                   CREASE_ERROR_FORMAT, "geometry");
  g_assert_cmpint (q->params.geometry, ==, CREASE_GEOMETRY_MOTION);
  g_assert_cmpint (q->params.detail, ==, CREASE_DETAIL_FOLDS);
  g_clear_pointer (&q, crease_project_free);
  q = load_broken (&t, "\"geometry\":\"tent\"", "\"geometry\":1", 1,
                   CREASE_ERROR_FORMAT, "geometry");
  g_assert_cmpint (q->params.geometry, ==, CREASE_GEOMETRY_MOTION);
  g_clear_pointer (&q, crease_project_free);
  q = load_broken (&t, "\"geometry\":\"tent\"", "\"geometry\":\"Motion\"", 1,
                   CREASE_ERROR_FORMAT, "“motion”");
  g_assert_cmpint (q->params.geometry, ==, CREASE_GEOMETRY_MOTION);
  tree_clear (&t);
}

/* A photo that is no longer there is reported; everything else still loads. */
static void
test_moved_photo (void)
{
  Tree t;
  g_autoptr (CreaseProject) p = NULL, q = NULL, o = NULL;
  g_autoptr (GPtrArray) problems = problems_new ();
  g_autoptr (GError) error = NULL;
  GError *e;
  CreaseInputs inputs;

  tree_init (&t);
  p = full_project (&t);
  save_ok (p, t.project);
  g_assert_cmpint (g_remove (t.image[1]), ==, 0);
  q = crease_project_load (t.project, problems, &error);
  g_assert_no_error (error);
  g_assert_nonnull (q);
  print_problems (problems);
  g_assert_cmpuint (problems->len, ==, 1);
  e = PROBLEM (problems, 0);
  g_assert_error (e, CREASE_ERROR, CREASE_ERROR_IO);
  g_assert_nonnull (strstr (e->message, "photos/b.png"));
  g_assert_nonnull (strstr (e->message, "source expression"));
  g_assert_nonnull (strstr (e->message, "moved"));
  assert_same_project (p, q);

  /* opening reports it once, and loads the rest (c.png is outside the folder: allowed) */
  g_ptr_array_set_size (problems, 0);
  crease_inputs_init (&inputs);
  o = crease_project_open (t.project, &inputs, TRUE, problems, &error);
  g_assert_no_error (error);
  g_assert_nonnull (o);
  print_problems (problems);
  g_assert_cmpuint (problems->len, ==, 1);
  g_assert_error (PROBLEM (problems, 0), CREASE_ERROR, CREASE_ERROR_IO);
  g_assert_nonnull (inputs.image[0]);
  g_assert_null (inputs.image[1]);
  g_assert_nonnull (inputs.image[2]);
  assert_same_landmarks (inputs.landmarks[0], p->landmarks[0]);
  g_assert_null (inputs.landmarks[1]);
  g_assert_null (inputs.labels);
  assert_same_params (&inputs.params, &p->params);

  /* crease_project_load_images alone reports it too */
  g_ptr_array_set_size (problems, 0);
  g_assert_false (crease_project_load_images (q, &inputs, problems));
  g_assert_cmpuint (problems->len, ==, 1);
  g_assert_error (PROBLEM (problems, 0), CREASE_ERROR, CREASE_ERROR_IO);
  g_assert_nonnull (strstr (PROBLEM (problems, 0)->message, "source expression"));
  crease_inputs_clear (&inputs);
  tree_clear (&t);
}

/* Cut and scrambled files: every load ends in a project or an error, never a crash or a
 * critical warning (the tests run with G_DEBUG=fatal-criticals). */
static void
test_garbage (void)
{
  Tree t;
  g_autoptr (CreaseProject) p = NULL;
  g_autoptr (GRand) rand = g_rand_new_with_seed (5);
  g_autofree char *text = NULL;
  gsize len;
  int fatal = 0, partial = 0;

  tree_init (&t);
  p = full_project (&t);
  save_ok (p, t.project);
  text = read_text (t.project);
  len = strlen (text);
  for (int round = 0; round < 400; round++)
    {
      g_autofree char *bad = g_strdup (text);
      g_autoptr (GPtrArray) problems = problems_new ();
      g_autoptr (GError) error = NULL;
      g_autoptr (CreaseProject) q = NULL;
      gsize cut = round < 200 ? len * round / 200 : len;

      for (int k = 0; round >= 200 && k < 1 + round % 4; k++)
        bad[g_rand_int_range (rand, 0, len)] = "{}[],:\"0-e.x \\"[g_rand_int_range (rand, 0, 14)];
      g_assert_true (g_file_set_contents (t.project, bad, cut, NULL));
      q = crease_project_load (t.project, problems, &error);
      g_assert_true ((q == NULL) == (error != NULL));
      fatal += q == NULL;
      partial += q != NULL && problems->len > 0;
    }
  g_test_message ("%d fatal, %d partial loads", fatal, partial);
  g_assert_cmpint (fatal, >, 0);
  g_assert_cmpint (partial, >, 0);
  tree_clear (&t);
}


int
main (int argc, char **argv)
{
  g_test_init (&argc, &argv, NULL);
  g_test_add_func ("/project/fatal", test_fatal);
  g_test_add_func ("/project/missing-sections", test_missing_sections);
  g_test_add_func ("/project/bad-landmarks", test_bad_landmarks);
  g_test_add_func ("/project/bad-hand", test_bad_hand);
  g_test_add_func ("/project/bad-regions", test_bad_regions);
  g_test_add_func ("/project/bad-parameters", test_bad_parameters);
  g_test_add_func ("/project/bad-sequence", test_bad_sequence);
  g_test_add_func ("/project/moved-photo", test_moved_photo);
  g_test_add_func ("/project/garbage", test_garbage);
  return g_test_run ();
}
