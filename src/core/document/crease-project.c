/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The .crease project file: the document, and reading it with json-glib (partial loads). */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include <json-glib/json-glib.h>

#include "crease-error.h"
#include "crease-file.h"
#include "crease-json.h"
#include "crease-project.h"
#include "crease-project-private.h"

const char *const crease_project_role_key[3] = { "source-neutral", "source-expression",
                                                "target-neutral" };

CreaseProject *
crease_project_new (void)
{
  CreaseProject *project = g_new0 (CreaseProject, 1);

  crease_params_init (&project->params);
  return project;
}

void
crease_project_free (CreaseProject *project)
{
  if (project == NULL)
    return;
  for (int role = 0; role < 3; role++)
    {
      g_free (project->image_path[role]);
      crease_landmarks_free (project->landmarks[role]);
    }
  crease_labels_free (project->labels);
  for (int r = 0; r <= CREASE_PROJECT_MAX_NAMES; r++)
    g_free (project->region_name[r]);
  g_free (project->sequence_path);
  g_free (project);
}

void
crease_project_set_inputs (CreaseProject *project, const CreaseInputs *inputs)
{
  g_return_if_fail (project != NULL && inputs != NULL);

  for (int role = 0; role < 3; role++)
    {
      crease_landmarks_free (project->landmarks[role]);
      project->landmarks[role] = inputs->landmarks[role]
                                 ? crease_landmarks_copy (inputs->landmarks[role]) : NULL;
    }
  crease_labels_free (project->labels);
  /* Shared, not copied: the document copies its map before it writes into it again. */
  project->labels = inputs->labels ? crease_labels_ref (inputs->labels) : NULL;
  project->params = inputs->params;
}

/* ---- reading ---- */

typedef struct {
  const char *path;       /* the project file, for messages */
  char *dir;              /* its directory, absolute */
  GPtrArray *problems;
} Reader;

static void problem (Reader *rd, CreaseErrorCode code, const char *format, ...)
  G_GNUC_PRINTF (3, 4);

static void
problem (Reader *rd, CreaseErrorCode code, const char *format, ...)
{
  g_autofree char *what = NULL;
  va_list args;

  if (rd->problems == NULL)
    return;
  va_start (args, format);
  what = g_strdup_vprintf (format, args);
  va_end (args);
  g_ptr_array_add (rd->problems, g_error_new (CREASE_ERROR, code, _("“%s”: %s"), rd->path, what));
}

/* The member @name of @obj, or NULL with a problem when it is missing. */
static JsonNode *
member (Reader *rd, JsonObject *obj, const char *section, const char *name)
{
  JsonNode *node = json_object_get_member (obj, name);

  if (node == NULL)
    problem (rd, CREASE_ERROR_FORMAT, _("“%s” has no “%s”; it is left empty"), section, name);
  return node;
}

/* The object member @name of the root, or NULL with a problem. */
static JsonObject *
section (Reader *rd, JsonObject *root, const char *name)
{
  JsonNode *node = json_object_get_member (root, name);

  if (node == NULL)
    {
      problem (rd, CREASE_ERROR_FORMAT, _("there is no “%s” section; it is left empty"), name);
      return NULL;
    }
  if (!JSON_NODE_HOLDS_OBJECT (node))
    {
      problem (rd, CREASE_ERROR_FORMAT, _("“%s” is not an object; it is left empty"), name);
      return NULL;
    }
  return json_node_get_object (node);
}

static gboolean
node_number (JsonNode *node, double *value)
{
  GType type;

  if (node == NULL || !JSON_NODE_HOLDS_VALUE (node))
    return FALSE;
  type = json_node_get_value_type (node);
  if (type == G_TYPE_INT64)
    *value = json_node_get_int (node);
  else if (type == G_TYPE_DOUBLE)
    *value = json_node_get_double (node);
  else
    return FALSE;
  return isfinite (*value);
}

/* A photo that is missing is reported as moved; one that is there but no file (a
 * directory, FIFO or device) as what it is. Nothing is opened that could block. */
static void
check_photo (Reader *rd, int role, const char *path)
{
  GStatBuf st;
  const char *kind;

  if (g_stat (path, &st) != 0)
    {
      problem (rd, CREASE_ERROR_IO,
               _("the %s photo is no longer at “%s”: it may have been moved or renamed; "
               "choose it again"), _(crease_role_name (role)), path);
      return;
    }
  kind = crease_file_kind (&st);
  if (kind != NULL)
    problem (rd, CREASE_ERROR_FORMAT, _("the %s photo “%s” is %s, not an image file; choose "
             "the photo again"), _(crease_role_name (role)), path, kind);
}

/* Linux reads a leading "//" as "/", but g_canonicalize_filename() keeps it (POSIX leaves
 * it to the system): kept, the same file had two names, and the project's own folder did
 * not hold the photos beside it. */
char *
crease_project_canonical (const char *name, const char *dir)
{
  char *path = g_canonicalize_filename (name, dir);

  if (path[0] == '/' && path[1] == '/')
    memmove (path, path + 1, strlen (path));
  return path;
}

/* Whether canonical @path is inside @dir or below it, also once symbolic links are
 * followed (a link in the folder may point out of it). */
gboolean
crease_project_in_folder (const char *path, const char *dir)
{
  g_autofree char *real_path = realpath (path, NULL);
  g_autofree char *real_dir = realpath (dir, NULL);
  gsize n = strlen (dir);

  if (strncmp (path, dir, n) != 0 || (path[n] != G_DIR_SEPARATOR && n > 1))
    return FALSE;
  if (real_path == NULL || real_dir == NULL)
    return TRUE;
  n = strlen (real_dir);
  return strncmp (real_path, real_dir, n) == 0 && (real_path[n] == G_DIR_SEPARATOR || n == 1);
}

static void
read_images (Reader *rd, JsonObject *root, CreaseProject *project)
{
  JsonObject *obj = section (rd, root, "images");

  for (int role = 0; obj != NULL && role < 3; role++)
    {
      JsonNode *node = member (rd, obj, "images", crease_project_role_key[role]);
      g_autofree char *name = NULL;

      if (node == NULL || JSON_NODE_HOLDS_NULL (node))
        continue;
      if (json_node_get_value_type (node) != G_TYPE_STRING || !*json_node_get_string (node))
        {
          problem (rd, CREASE_ERROR_FORMAT, _("the %s photo is not a file name"),
                   _(crease_role_name (role)));
          continue;
        }
      name = g_filename_from_utf8 (json_node_get_string (node), -1, NULL, NULL, NULL);
      if (name == NULL)
        {
          problem (rd, CREASE_ERROR_FORMAT, _("the file name of the %s photo cannot be used here"),
                   _(crease_role_name (role)));
          continue;
        }
      project->image_path[role] = crease_project_canonical (name, rd->dir);
      project->outside[role] = !crease_project_in_folder (project->image_path[role], rd->dir);
      check_photo (rd, role, project->image_path[role]);
    }
}

#define MAX_COORDINATE 1e18

static CreaseLandmarks *
read_point_list (Reader *rd, JsonNode *node, int role)
{
  JsonArray *array;
  g_autoptr (CreaseLandmarks) landmarks = NULL;
  guint n;

  if (!JSON_NODE_HOLDS_ARRAY (node))
    {
      problem (rd, CREASE_ERROR_FORMAT, _("the %s landmarks are not a list of [x, y] points; "
               "they are left out"), _(crease_role_name (role)));
      return NULL;
    }
  array = json_node_get_array (node);
  n = json_array_get_length (array);
  if (n != CREASE_N_IBUG && n != CREASE_N_FULL)
    {
      problem (rd, CREASE_ERROR_FORMAT, _("there are %u %s landmarks, not %d or %d; they are "
               "left out"), n, _(crease_role_name (role)), CREASE_N_IBUG, CREASE_N_FULL);
      return NULL;
    }
  landmarks = crease_landmarks_new (n);
  for (guint k = 0; k < n; k++)
    {
      JsonNode *pt = json_array_get_element (array, k);
      JsonArray *xy = JSON_NODE_HOLDS_ARRAY (pt) ? json_node_get_array (pt) : NULL;

      if (xy == NULL || json_array_get_length (xy) != 2
          || !node_number (json_array_get_element (xy, 0), &landmarks->points[k].x)
          || !node_number (json_array_get_element (xy, 1), &landmarks->points[k].y))
        {
          problem (rd, CREASE_ERROR_FORMAT, _("%s landmark %u is not a pair of finite numbers "
                   "[x, y]; the %s landmarks are left out"), _(crease_role_name (role)), k,
                   _(crease_role_name (role)));
          return NULL;
        }
      /* No photo reaches this far, and an integer over 2^63 could not be written back as
       * the same number (crease_json_add_number() nudges it). */
      if (fabs (landmarks->points[k].x) > MAX_COORDINATE
          || fabs (landmarks->points[k].y) > MAX_COORDINATE)
        {
          problem (rd, CREASE_ERROR_FORMAT, _("%s landmark %u lies beyond any photo (a "
                   "coordinate over 10^18 pixels); the %s landmarks are left out"),
                   _(crease_role_name (role)), k, _(crease_role_name (role)));
          return NULL;
        }
    }
  return g_steal_pointer (&landmarks);
}

static void
read_landmarks (Reader *rd, JsonObject *root, CreaseProject *project)
{
  JsonObject *obj = section (rd, root, "landmarks");

  for (int role = 0; obj != NULL && role < 3; role++)
    {
      JsonNode *node = member (rd, obj, "landmarks", crease_project_role_key[role]);

      if (node != NULL && !JSON_NODE_HOLDS_NULL (node))
        project->landmarks[role] = read_point_list (rd, node, role);
    }
}

/* The marks of @role's points placed by hand: a list of true/false, one per landmark. */
static void
read_hand_list (Reader *rd, JsonNode *node, int role, CreaseLandmarks *landmarks)
{
  JsonArray *array = JSON_NODE_HOLDS_ARRAY (node) ? json_node_get_array (node) : NULL;
  g_autofree gboolean *hand = NULL;

  /* Marks of landmarks absent, or left out with a problem of their own, go with them. */
  if (landmarks == NULL)
    return;
  if (array == NULL || json_array_get_length (array) != (guint) landmarks->n)
    {
      problem (rd, CREASE_ERROR_FORMAT, _("the %s marks in “hand_placed” are not a list of %d "
               "true/false values, one per landmark; they are left out"),
               _(crease_role_name (role)), landmarks->n);
      return;
    }
  hand = g_new0 (gboolean, landmarks->n);
  for (int k = 0; k < landmarks->n; k++)
    {
      JsonNode *v = json_array_get_element (array, k);

      if (!JSON_NODE_HOLDS_VALUE (v) || json_node_get_value_type (v) != G_TYPE_BOOLEAN)
        {
          problem (rd, CREASE_ERROR_FORMAT, _("the %s mark %d in “hand_placed” is not true or "
                   "false; the %s marks are left out"), _(crease_role_name (role)), k,
                   _(crease_role_name (role)));
          return;
        }
      hand[k] = json_node_get_boolean (v);
    }
  for (int k = 0; k < landmarks->n; k++)
    crease_landmarks_set_hand (landmarks, k, hand[k]);
}

/* The optional "hand_placed" section (doc/algorithm.md §1): older projects have none, and
 * a role it leaves out has no point placed by hand. */
static void
read_hand (Reader *rd, JsonObject *root, CreaseProject *project)
{
  JsonNode *node = json_object_get_member (root, "hand_placed");
  JsonObject *obj;

  if (node == NULL)
    return;
  if (!JSON_NODE_HOLDS_OBJECT (node))
    {
      problem (rd, CREASE_ERROR_FORMAT, _("“%s” is not an object; it is left empty"),
               "hand_placed");
      return;
    }
  obj = json_node_get_object (node);
  for (int role = 0; role < 3; role++)
    {
      JsonNode *list = json_object_get_member (obj, crease_project_role_key[role]);

      if (list != NULL && !JSON_NODE_HOLDS_NULL (list))
        read_hand_list (rd, list, role, project->landmarks[role]);
    }
}

static void
read_region_names (Reader *rd, JsonNode *node, CreaseProject *project)
{
  g_autoptr (GList) keys = NULL;
  JsonObject *obj;

  if (!JSON_NODE_HOLDS_OBJECT (node))
    {
      problem (rd, CREASE_ERROR_FORMAT, _("the region names are not an object; they are left out"));
      return;
    }
  obj = json_node_get_object (node);
  keys = json_object_get_members (obj);
  for (GList *l = keys; l != NULL; l = l->next)
    {
      const char *key = l->data;
      JsonNode *value = json_object_get_member (obj, key);
      char *end = NULL;
      gint64 r = g_ascii_strtoll (key, &end, 10);

      if (end == key || *end != '\0' || r < 1 || r > CREASE_PROJECT_MAX_NAMES)
        problem (rd, CREASE_ERROR_FORMAT, _("a region name is given for “%s”, but only regions "
                 "1 to %d have names; it is left out"), key, CREASE_PROJECT_MAX_NAMES);
      else if (!JSON_NODE_HOLDS_VALUE (value) || json_node_get_value_type (value) != G_TYPE_STRING)
        problem (rd, CREASE_ERROR_FORMAT, _("the name of region %s is not a string; it is "
                 "left out"), key);
      else
        {
          g_free (project->region_name[r]);
          project->region_name[r] = g_strdup (json_node_get_string (value));
        }
    }
}

static void
read_regions (Reader *rd, JsonObject *root, CreaseProject *project)
{
  JsonObject *obj = section (rd, root, "regions");
  JsonNode *node;

  if (obj == NULL)
    return;
  node = member (rd, obj, "regions", "names");
  if (node != NULL)
    read_region_names (rd, node, project);
  node = member (rd, obj, "regions", "map");
  if (node == NULL || JSON_NODE_HOLDS_NULL (node))
    return;
  if (json_node_get_value_type (node) != G_TYPE_STRING)
    problem (rd, CREASE_ERROR_FORMAT, _("the region map is not a base64 string; it is left out"));
  else
    {
      g_autoptr (GError) error = NULL;
      gsize len = 0;
      g_autofree guchar *png = g_base64_decode (json_node_get_string (node), &len);

      project->labels = crease_project_labels_from_png (png, len, &error);
      if (project->labels == NULL)
        problem (rd, error->domain == CREASE_ERROR ? error->code : CREASE_ERROR_FORMAT,
                 _("the region map cannot be read (%s); it is left out"), error->message);
    }
}

static void
read_parameter (Reader *rd, JsonObject *obj, const char *name, CreaseParam param,
                double *value)
{
  JsonNode *node = json_object_get_member (obj, name);
  g_autoptr (GError) error = NULL;
  g_autofree char *what = g_strdup_printf ("the parameter “%s”", name);
  double v = NAN;

  if (node == NULL)
    problem (rd, CREASE_ERROR_FORMAT, _("the parameter “%s” is missing; the default %g is used"),
             name, *value);
  else if (!node_number (node, &v))
    problem (rd, CREASE_ERROR_FORMAT, _("the parameter “%s” is not a finite number; the "
             "default %g is used"), name, *value);
  else if (!crease_param_check (param, v, what, &error))
    problem (rd, CREASE_ERROR_FORMAT, _("%s; the default %g is used"), error->message, *value);
  else
    *value = v;
}

static void
read_lambdas (Reader *rd, JsonNode *node, CreaseParams *params)
{
  g_autoptr (GList) keys = NULL;
  JsonObject *obj;

  if (!JSON_NODE_HOLDS_OBJECT (node))
    {
      problem (rd, CREASE_ERROR_FORMAT, _("the lambda overrides are not an object; lambda is "
               "measured from the photos"));
      return;
    }
  obj = json_node_get_object (node);
  keys = json_object_get_members (obj);
  for (GList *l = keys; l != NULL; l = l->next)
    {
      const char *key = l->data;
      JsonNode *value = json_object_get_member (obj, key);
      char *end = NULL;
      gint64 r = g_ascii_strtoll (key, &end, 10);
      double v;

      if (end == key || *end != '\0' || r < 1 || r >= CREASE_MAX_REGIONS)
        problem (rd, CREASE_ERROR_FORMAT, _("a lambda is given for region “%s”, which cannot "
                 "exist (1 to %d); it is left out"), key, CREASE_MAX_REGIONS - 1);
      else if (!node_number (value, &v))
        problem (rd, CREASE_ERROR_FORMAT, _("the lambda of region %s is not a finite number; "
                 "it is measured from the photos instead"), key);
      else
        {
          g_autoptr (GError) error = NULL;
          g_autofree char *what = g_strdup_printf ("the lambda of region %s", key);

          if (crease_param_check (CREASE_PARAM_LAMBDA, v, what, &error))
            params->lambda_override[r] = v;
          else
            problem (rd, CREASE_ERROR_FORMAT, _("%s; it is measured from the photos instead"),
                     error->message);
        }
    }
}

/* An optional switch: absent is the default, a name it does not know a problem. */
static const char *
read_switch (Reader *rd, JsonObject *obj, const char *name, const char *choices)
{
  JsonNode *node = json_object_get_member (obj, name);

  if (node == NULL)
    return NULL;
  if (JSON_NODE_HOLDS_VALUE (node) && json_node_get_value_type (node) == G_TYPE_STRING)
    return json_node_get_string (node);
  problem (rd, CREASE_ERROR_FORMAT, _("the parameter “%s” is not one of %s; the default is "
           "used"), name, choices);
  return NULL;
}

static void
read_switches (Reader *rd, JsonObject *obj, CreaseParams *params)
{
  const char *v;

  v = read_switch (rd, obj, "mouth", "“source”, “target”");
  if (v && !crease_mouth_mode_parse (v, &params->mouth))
    problem (rd, CREASE_ERROR_FORMAT, _("the parameter “mouth” is “%s”, not “source” or "
             "“target”; the default is used"), v);
  v = read_switch (rd, obj, "align_source", "“on”, “off”");
  if (v && !crease_align_mode_parse (v, &params->align_source))
    problem (rd, CREASE_ERROR_FORMAT, _("the parameter “align_source” is “%s”, not “on” or "
             "“off”; the default is used"), v);
  v = read_switch (rd, obj, "colour", "“keep-chroma”, “luma”");
  if (v && !crease_colour_mode_parse (v, &params->colour))
    problem (rd, CREASE_ERROR_FORMAT, _("the parameter “colour” is “%s”, not “keep-chroma” "
             "or “luma”; the default is used"), v);
  v = read_switch (rd, obj, "detail", "“folds”, “all”");
  if (v && !crease_detail_mode_parse (v, &params->detail))
    problem (rd, CREASE_ERROR_FORMAT, _("the parameter “detail” is “%s”, not “folds” or "
             "“all”; the default is used"), v);
  v = read_switch (rd, obj, "geometry", "“dawf”, “motion”, “tent”");
  if (v && !crease_geometry_parse (v, &params->geometry))
    problem (rd, CREASE_ERROR_FORMAT, _("the parameter “geometry” is “%s”, not “dawf”, "
             "“motion” or “tent”; the default is used"), v);
}

static void
read_parameters (Reader *rd, JsonObject *root, CreaseProject *project)
{
  JsonObject *obj = section (rd, root, "parameters");
  JsonNode *node;

  if (obj == NULL)
    return;
  /* The ranges are crease_param_check ()'s, the same as the CLI's and the editor's. */
  read_parameter (rd, obj, "d0", CREASE_PARAM_D0, &project->params.d0);
  read_parameter (rd, obj, "eri_sigma", CREASE_PARAM_ERI_SIGMA, &project->params.eri_sigma);
  read_parameter (rd, obj, "eri_epsilon", CREASE_PARAM_ERI_EPSILON,
                  &project->params.eri_epsilon);
  /* MD's and the intensity came later: a project saved before them has none, and is not
   * wrong. */
  if (json_object_has_member (obj, "md_gain"))
    read_parameter (rd, obj, "md_gain", CREASE_PARAM_MD_GAIN, &project->params.md_gain);
  if (json_object_has_member (obj, "md_width"))
    read_parameter (rd, obj, "md_width", CREASE_PARAM_MD_WIDTH, &project->params.md_width);
  if (json_object_has_member (obj, "intensity"))
    read_parameter (rd, obj, "intensity", CREASE_PARAM_INTENSITY, &project->params.intensity);
  node = member (rd, obj, "parameters", "lambda");
  if (node != NULL)
    read_lambdas (rd, node, &project->params);
  read_switches (rd, obj, &project->params);
}

/* The root object, its "format" checked; NULL with @error on a fatal problem. */
static JsonObject *
read_root (JsonParser *parser, const char *path, GError **error)
{
  JsonNode *root = json_parser_get_root (parser), *format;
  JsonObject *obj;
  gint64 version;

  if (root == NULL || !JSON_NODE_HOLDS_OBJECT (root))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   _("“%s” is not a Crease project: %s"), path,
                   root == NULL ? "it is empty" : "it does not hold a JSON object");
      return NULL;
    }
  obj = json_node_get_object (root);
  format = json_object_get_member (obj, "format");
  if (format == NULL || !JSON_NODE_HOLDS_VALUE (format)
      || json_node_get_value_type (format) != G_TYPE_INT64 || json_node_get_int (format) < 1)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   _("“%s” is not a Crease project: it has no “format” version number"), path);
      return NULL;
    }
  version = json_node_get_int (format);
  if (version > CREASE_PROJECT_FORMAT)
    {
      g_autofree char *newer = g_strdup_printf ("%" G_GINT64_FORMAT, version);

      g_set_error (error, CREASE_ERROR, CREASE_ERROR_UNSUPPORTED,
                   _("“%s” was saved by a newer Crease (project format %s; "
                   "this version reads format %d and older): update Crease to open it"),
                   path, newer, CREASE_PROJECT_FORMAT);
      return NULL;
    }
  return obj;
}

/* A NUL byte, or a \u0000 escape (a backslash that is not itself escaped). */
static gboolean
has_nul (const char *text, gsize len)
{
  if (memchr (text, '\0', len) != NULL)
    return TRUE;
  for (gsize i = 0; i + 1 < len; i++)
    if (text[i] == '\\')
      {
        if (text[i + 1] == 'u' && len - i >= 6 && memcmp (text + i + 2, "0000", 4) == 0)
          return TRUE;
        i++;
      }
  return FALSE;
}

CreaseProject *
crease_project_parse (const char *text, gsize len, const char *path, GPtrArray *problems,
                      GError **error)
{
  g_autoptr (JsonParser) parser = json_parser_new_immutable ();
  g_autoptr (GError) local = NULL;
  g_autofree char *abs = NULL;
  g_autoptr (CreaseProject) project = NULL;
  JsonObject *root;
  Reader rd = { path, NULL, problems };

  g_return_val_if_fail (path != NULL && (text != NULL || len == 0), NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  /* json-glib recurses once per level with no limit: 100 000 "[" overflow the stack. */
  if (crease_json_depth (text, len, CREASE_MAX_JSON_DEPTH) > CREASE_MAX_JSON_DEPTH)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   _("“%s” is not a Crease project: its JSON is nested more than %d levels "
                   "deep (a project has 4)"), path, CREASE_MAX_JSON_DEPTH);
      return NULL;
    }
  /* json-glib hands strings out NUL-terminated: "tn.jpg\u0000.png" would open tn.jpg. */
  if (has_nul (text, len))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   _("“%s” is not a Crease project: it holds a NUL character (\\u0000), which "
                   "no file or region name can contain"), path);
      return NULL;
    }
  if (!json_parser_load_from_data (parser, text, len, &local))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FORMAT,
                   _("“%s” is not a Crease project: it is not valid JSON (%s)"), path,
                   local->message);
      return NULL;
    }
  root = read_root (parser, path, error);
  if (root == NULL)
    return NULL;
  abs = crease_project_canonical (path, NULL);
  rd.dir = g_path_get_dirname (abs);
  project = crease_project_new ();
  read_images (&rd, root, project);
  read_landmarks (&rd, root, project);
  read_hand (&rd, root, project);
  read_regions (&rd, root, project);
  read_parameters (&rd, root, project);
  crease_project_read_sequence (root, path, rd.dir, project, problems);
  g_free (rd.dir);
  return g_steal_pointer (&project);
}

CreaseProject *
crease_project_load (const char *path, GPtrArray *problems, GError **error)
{
  g_autofree char *text = NULL;
  gsize len = 0;

  g_return_val_if_fail (path != NULL, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  if (!crease_file_read (path, "the project", CREASE_MAX_PROJECT_BYTES, &text, &len, error))
    return NULL;
  return crease_project_parse (text, len, path, problems, error);
}
