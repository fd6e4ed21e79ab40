/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Landmark sets: the iBUG parts and mirror pairs, strict .pts reading and writing. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <math.h>
#include <string.h>

#include "crease-error.h"
#include "crease-file.h"
#include "crease-landmarks.h"

CreaseLandmarks *
crease_landmarks_new (int n)
{
  CreaseLandmarks *landmarks;

  g_return_val_if_fail (n == CREASE_N_IBUG || n == CREASE_N_FULL, NULL);

  landmarks = g_new0 (CreaseLandmarks, 1);
  landmarks->n = n;
  landmarks->points = g_new0 (CreasePoint, n);
  return landmarks;
}

CreaseLandmarks *
crease_landmarks_copy (const CreaseLandmarks *landmarks)
{
  CreaseLandmarks *copy;

  g_return_val_if_fail (landmarks != NULL, NULL);

  copy = crease_landmarks_new (landmarks->n);
  memcpy (copy->points, landmarks->points, sizeof (CreasePoint) * landmarks->n);
  if (landmarks->hand)
    copy->hand = g_memdup2 (landmarks->hand, sizeof (gboolean) * landmarks->n);
  return copy;
}

void
crease_landmarks_free (CreaseLandmarks *landmarks)
{
  if (landmarks == NULL)
    return;
  g_free (landmarks->points);
  g_free (landmarks->hand);
  g_free (landmarks);
}

gboolean
crease_landmarks_equal (const CreaseLandmarks *a, const CreaseLandmarks *b)
{
  g_return_val_if_fail (a != NULL && b != NULL, FALSE);

  if (a->n != b->n)
    return FALSE;
  for (int i = 0; i < a->n; i++)
    if (a->points[i].x != b->points[i].x || a->points[i].y != b->points[i].y
        || crease_landmarks_is_hand (a, i) != crease_landmarks_is_hand (b, i))
      return FALSE;
  return TRUE;
}

gboolean
crease_landmarks_is_hand (const CreaseLandmarks *landmarks, int index)
{
  return landmarks->hand != NULL && index >= 0 && index < landmarks->n
         && landmarks->hand[index];
}

void
crease_landmarks_set_hand (CreaseLandmarks *landmarks, int index, gboolean hand)
{
  g_return_if_fail (landmarks != NULL && index >= 0 && index < landmarks->n);

  if (landmarks->hand == NULL && !hand)
    return;
  if (landmarks->hand == NULL)
    landmarks->hand = g_new0 (gboolean, landmarks->n);
  landmarks->hand[index] = hand != FALSE;
  if (!crease_landmarks_any_hand (landmarks))
    crease_landmarks_clear_hand (landmarks);
}

gboolean
crease_landmarks_any_hand (const CreaseLandmarks *landmarks)
{
  for (int i = 0; landmarks->hand != NULL && i < landmarks->n; i++)
    if (landmarks->hand[i])
      return TRUE;
  return FALSE;
}

void
crease_landmarks_clear_hand (CreaseLandmarks *landmarks)
{
  g_clear_pointer (&landmarks->hand, g_free);
}

/* ---- .pts ---- */

typedef struct {
  const char *name;    /* display name of the file */
  char **lines;
  int n_lines;
  int line;            /* 0-based index of the current line */
} PtsReader;

static G_GNUC_PRINTF (3, 4) void
pts_error (PtsReader *r, GError **error, const char *format, ...)
{
  g_autofree char *what = NULL;
  va_list args;

  va_start (args, format);
  what = g_strdup_vprintf (format, args);
  va_end (args);
  g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS, _("%s, line %d: %s"), r->name,
               r->line + 1, what);
}

/* The current line, blanks stripped; NULL past the end. */
static const char *
pts_peek (PtsReader *r)
{
  return r->line < r->n_lines ? r->lines[r->line] : NULL;
}

/* A line cut to 40 characters, for messages. */
static char *
shorten (const char *line)
{
  if (g_utf8_strlen (line, -1) <= 40)
    return g_strdup (line);
  return g_strdup_printf ("%.*s…", (int) (g_utf8_offset_to_pointer (line, 40) - line), line);
}

/* Reads "key: value" with an integer value. */
static gboolean
pts_header (PtsReader *r, const char *key, gint64 *value, GError **error)
{
  const char *line = pts_peek (r);
  g_autofree char *shown = NULL;
  gsize klen = strlen (key);
  char *end;

  if (line != NULL && strncmp (line, key, klen) == 0 && line[klen] == ':')
    {
      const char *v = line + klen + 1;

      while (*v == ' ' || *v == '\t')
        v++;
      if (g_ascii_isdigit (*v))
        {
          *value = g_ascii_strtoll (v, &end, 10);
          if (*end == '\0')
            {
              /* A count past 10^9 is "too many" whatever it is: no overflowed value. */
              if (end - v > 9)
                *value = G_MAXINT64;
              r->line++;
              return TRUE;
            }
        }
    }
  shown = shorten (line ? line : "");
  if (line == NULL)
    pts_error (r, error, "the file ends where “%s: …” was expected", key);
  else
    pts_error (r, error, "expected “%s: <number>”, found “%s”", key, shown);
  return FALSE;
}

static gboolean
pts_brace (PtsReader *r, const char *brace, const char *after, GError **error)
{
  const char *line = pts_peek (r);
  g_autofree char *shown = NULL;

  if (g_strcmp0 (line, brace) == 0)
    {
      r->line++;
      return TRUE;
    }
  if (line == NULL)
    {
      pts_error (r, error, "the file ends where “%s” was expected %s", brace, after);
      return FALSE;
    }
  shown = shorten (line);
  pts_error (r, error, "expected “%s” %s, found “%s”", brace, after, shown);
  return FALSE;
}

static gboolean
parse_number (const char *token, double *value)
{
  char *end;

  if (*token == '\0' || strpbrk (token, "xX") != NULL)
    return FALSE;
  *value = g_ascii_strtod (token, &end);
  return *end == '\0';
}

/* "x y": two numbers separated by blanks (possibly NaN or infinite). */
static gboolean
parse_pair (const char *line, double *x, double *y)
{
  g_auto (GStrv) tokens = g_strsplit_set (line, " \t", -1);
  const char *t[3] = { NULL, NULL, NULL };
  int k = 0;

  for (int i = 0; tokens[i] != NULL; i++)
    if (*tokens[i] != '\0')
      {
        if (k == 2)
          return FALSE;
        t[k++] = tokens[i];
      }
  return k == 2 && parse_number (t[0], x) && parse_number (t[1], y);
}

static gboolean
pts_point (PtsReader *r, int index, int n, CreasePoint *p, GError **error)
{
  const char *line = pts_peek (r);
  g_autofree char *shown = NULL;
  double x, y;

  if (line == NULL)
    {
      pts_error (r, error, "the file ends after %d of the %d points n_points announces",
                 index, n);
      return FALSE;
    }
  if (strcmp (line, "}") == 0)
    {
      pts_error (r, error, "“}” after only %d of the %d points n_points announces", index, n);
      return FALSE;
    }
  shown = shorten (line);
  if (!parse_pair (line, &x, &y))
    {
      pts_error (r, error, "landmark %d: “%s” is not two numbers “x y”", index, shown);
      return FALSE;
    }
  if (!isfinite (x) || !isfinite (y))
    {
      pts_error (r, error, "landmark %d: “%s” is not a finite position", index, shown);
      return FALSE;
    }
  p->x = x - 1.0;
  p->y = y - 1.0;
  r->line++;
  return TRUE;
}

static CreaseLandmarks *
pts_parse (PtsReader *r, GError **error)
{
  g_autoptr (CreaseLandmarks) landmarks = NULL;
  gint64 version, n;

  if (!pts_header (r, "version", &version, error))
    return NULL;
  if (version != 1)
    {
      r->line--;
      if (version == G_MAXINT64)
        pts_error (r, error, "the version number is too large (only 1 is supported)");
      else
        pts_error (r, error, "version %" G_GINT64_FORMAT " is not supported (only 1)",
                   version);
      return NULL;
    }
  if (!pts_header (r, "n_points", &n, error))
    return NULL;
  if (n != CREASE_N_IBUG && n != CREASE_N_FULL)
    {
      g_autofree char *count = n == G_MAXINT64 ? g_strdup ("too many")
                               : g_strdup_printf ("%" G_GINT64_FORMAT, n);

      r->line--;
      pts_error (r, error, "n_points is %s; a landmark file must have %d points (iBUG 68) "
                 "or %d (with the 11 forehead points)", count, CREASE_N_IBUG, CREASE_N_FULL);
      return NULL;
    }
  if (!pts_brace (r, "{", "after n_points", error))
    return NULL;
  landmarks = crease_landmarks_new (n);
  for (int i = 0; i < n; i++)
    if (!pts_point (r, i, n, &landmarks->points[i], error))
      return NULL;
  {
    double x, y;

    if (pts_peek (r) != NULL && parse_pair (pts_peek (r), &x, &y))
      {
        pts_error (r, error, "more points than the %d n_points announces", (int) n);
        return NULL;
      }
  }
  if (!pts_brace (r, "}", "after the last point", error))
    return NULL;
  for (; pts_peek (r) != NULL; r->line++)
    if (*pts_peek (r) != '\0')
      {
        g_autofree char *shown = shorten (pts_peek (r));

        pts_error (r, error, "unexpected “%s” after the closing “}”", shown);
        return NULL;
      }
  return g_steal_pointer (&landmarks);
}

CreaseLandmarks *
crease_landmarks_parse (const char *data, gsize len, const char *name, GError **error)
{
  g_autofree char *contents = NULL;
  g_auto (GStrv) lines = NULL;
  PtsReader r = { 0 };

  g_return_val_if_fail (data != NULL || len == 0, NULL);
  g_return_val_if_fail (name != NULL, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  if (len > CREASE_MAX_PTS_BYTES)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_TOO_LARGE,
                   _("%s is over %d kB: it is no iBUG .pts landmark file"), name,
                   CREASE_MAX_PTS_BYTES / 1024);
      return NULL;
    }
  if (memchr (data, '\0', len) != NULL || !g_utf8_validate (data, len, NULL))
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                   _("%s is not a text file: expected iBUG .pts landmarks"), name);
      return NULL;
    }
  /* Some editors start a UTF-8 file with a byte-order mark, which is no part of the text. */
  if (len >= 3 && memcmp (data, "\xef\xbb\xbf", 3) == 0)
    {
      data += 3;
      len -= 3;
    }
  contents = g_strndup (data, len);
  lines = g_strsplit (contents, "\n", -1);
  for (int i = 0; lines[i] != NULL; i++)
    g_strstrip (lines[i]);   /* also drops the \r of CRLF files */
  r.name = name;
  r.lines = lines;
  r.n_lines = g_strv_length (lines);
  return pts_parse (&r, error);
}

CreaseLandmarks *
crease_landmarks_load (const char *path, GError **error)
{
  g_autofree char *contents = NULL;
  g_autofree char *name = NULL;
  gsize len;

  g_return_val_if_fail (path != NULL, NULL);
  g_return_val_if_fail (error == NULL || *error == NULL, NULL);

  if (!crease_file_read (path, "landmarks", CREASE_MAX_PTS_BYTES, &contents, &len, error))
    return NULL;
  name = g_filename_display_name (path);
  return crease_landmarks_parse (contents, len, name, error);
}

/* The shortest decimal that reads back as the same double. */
static void
format_coordinate (GString *out, double v)
{
  char buf[G_ASCII_DTOSTR_BUF_SIZE];

  g_ascii_formatd (buf, sizeof buf, "%.15g", v);
  if (g_ascii_strtod (buf, NULL) != v)
    g_ascii_formatd (buf, sizeof buf, "%.17g", v);
  g_string_append (out, buf);
}

char *
crease_path_beside (const char *image_path, const char *suffix)
{
  g_autofree char *stem = NULL;
  const char *name, *dot;

  g_return_val_if_fail (image_path != NULL && suffix != NULL, NULL);

  name = strrchr (image_path, G_DIR_SEPARATOR);
  name = name != NULL ? name + 1 : image_path;
  dot = strrchr (name, '.');
  if (dot == NULL || dot == name)
    return g_strconcat (image_path, suffix, NULL);
  stem = g_strndup (image_path, dot - image_path);
  return g_strconcat (stem, suffix, NULL);
}

GBytes *
crease_landmarks_to_bytes (const CreaseLandmarks *landmarks)
{
  GString *out;

  g_return_val_if_fail (landmarks != NULL, NULL);

  out = g_string_new (NULL);
  g_string_append_printf (out, "version: 1\nn_points: %d\n{\n", landmarks->n);
  for (int i = 0; i < landmarks->n; i++)
    {
      format_coordinate (out, landmarks->points[i].x + 1.0);
      g_string_append_c (out, ' ');
      format_coordinate (out, landmarks->points[i].y + 1.0);
      g_string_append_c (out, '\n');
    }
  g_string_append (out, "}\n");
  return g_string_free_to_bytes (out);
}

gboolean
crease_landmarks_save (const CreaseLandmarks *landmarks, const char *path, GError **error)
{
  g_autoptr (GBytes) out = NULL;
  g_autoptr (GError) local = NULL;
  gsize len = 0;
  const char *data;

  g_return_val_if_fail (landmarks != NULL, FALSE);
  g_return_val_if_fail (path != NULL, FALSE);
  g_return_val_if_fail (error == NULL || *error == NULL, FALSE);

  out = crease_landmarks_to_bytes (landmarks);
  data = g_bytes_get_data (out, &len);
  if (!g_file_set_contents (path, data, len, &local))
    {
      g_autofree char *name = g_filename_display_name (path);

      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot write landmarks %s: %s"),
                   name, local->message);
      return FALSE;
    }
  return TRUE;
}

gboolean
crease_landmarks_check (const CreaseLandmarks *landmarks, int width, int height,
                        const char *what, GError **error)
{
  g_return_val_if_fail (landmarks != NULL, FALSE);
  g_return_val_if_fail (what != NULL, FALSE);

  for (int i = 0; i < landmarks->n; i++)
    {
      CreasePoint p = landmarks->points[i];

      if (!isfinite (p.x) || !isfinite (p.y))
        {
          g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                       _("Landmark %d of the %s face (%s) is not a finite position: "
                       "place it again"), i, what, _(crease_part_name (crease_part_of (i))));
          return FALSE;
        }
      if (p.x < 0.0 || p.y < 0.0 || p.x > width - 1 || p.y > height - 1)
        {
          g_set_error (error, CREASE_ERROR, CREASE_ERROR_LANDMARKS,
                       _("Landmark %d of the %s face (%s) at (%.6g, %.6g) lies outside the "
                       "%d × %d image: move it inside"), i, what,
                       _(crease_part_name (crease_part_of (i))), p.x, p.y, width, height);
          return FALSE;
        }
    }
  return TRUE;
}

/* ---- parts ---- */

CreasePart
crease_part_of (int index)
{
  g_return_val_if_fail (index >= 0 && index < CREASE_N_FULL, CREASE_PART_PROFILE);

  if (index <= 16 || index >= CREASE_N_IBUG)
    return CREASE_PART_PROFILE;
  if (index <= 21)
    return CREASE_PART_RIGHT_BROW;
  if (index <= 26)
    return CREASE_PART_LEFT_BROW;
  if (index <= 35)
    return CREASE_PART_NOSE;
  if (index <= 41)
    return CREASE_PART_RIGHT_EYE;
  if (index <= 47)
    return CREASE_PART_LEFT_EYE;
  if (index <= 59)
    return CREASE_PART_MOUTH;
  return CREASE_PART_LIP;
}

const char *
crease_part_name (CreasePart part)
{
  static const char *const names[CREASE_N_PARTS] = {
    "profile", "right brow", "left brow", "nose", "right eye", "left eye", "mouth",
    "inner lip",
  };

  g_return_val_if_fail (part >= 0 && part < CREASE_N_PARTS, "");

  return names[part];
}

int
crease_part_indices (CreasePart part, int n_points, int *indices)
{
  int k = 0;

  g_return_val_if_fail (n_points == CREASE_N_IBUG || n_points == CREASE_N_FULL, 0);
  g_return_val_if_fail (indices != NULL, 0);

  for (int i = 0; i < n_points; i++)
    if (crease_part_of (i) == part)
      indices[k++] = i;
  return k;
}

int
crease_landmark_mirror (int index)
{
  /* The iBUG 68 symmetric pairs (-1: on the midline). */
  static const gint8 partner[CREASE_N_IBUG] = {
    16, 15, 14, 13, 12, 11, 10, 9, -1, 7, 6, 5, 4, 3, 2, 1, 0,    /* jaw */
    26, 25, 24, 23, 22, 21, 20, 19, 18, 17,                       /* brows */
    -1, -1, -1, -1, 35, 34, -1, 32, 31,                           /* nose */
    45, 44, 43, 42, 47, 46, 39, 38, 37, 36, 41, 40,               /* eyes */
    54, 53, 52, -1, 50, 49, 48, 59, 58, -1, 56, 55,               /* outer lip */
    64, 63, -1, 61, 60, 67, -1, 65,                               /* inner lip */
  };

  g_return_val_if_fail (index >= 0 && index < CREASE_N_FULL, index);

  if (index >= CREASE_N_IBUG)   /* forehead, temple to temple */
    return CREASE_N_IBUG + CREASE_N_FULL - 1 - index;
  return partner[index] < 0 ? index : partner[index];
}

/* ---- measures ---- */

const int crease_ibug_right_eye[6] = { 36, 37, 38, 39, 40, 41 };
const int crease_ibug_left_eye[6] = { 42, 43, 44, 45, 46, 47 };
const int crease_ibug_brows[10] = { 17, 18, 19, 20, 21, 22, 23, 24, 25, 26 };
const int crease_ibug_outer_lip[12] = { 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59 };
const int crease_ibug_outer_upper_lip[7] = { 48, 49, 50, 51, 52, 53, 54 };
const int crease_ibug_outer_lower_lip[7] = { 54, 55, 56, 57, 58, 59, 48 };
const int crease_ibug_inner_upper_lip[5] = { 60, 61, 62, 63, 64 };
const int crease_ibug_inner_lower_lip[5] = { 64, 65, 66, 67, 60 };

CreasePoint
crease_landmarks_centroid (const CreaseLandmarks *landmarks, const int *indices, int n)
{
  CreasePoint c = { 0.0, 0.0 };

  g_return_val_if_fail (landmarks != NULL && indices != NULL && n > 0, c);

  for (int i = 0; i < n; i++)
    {
      c.x += landmarks->points[indices[i]].x;
      c.y += landmarks->points[indices[i]].y;
    }
  c.x /= n;
  c.y /= n;
  return c;
}

double
crease_landmarks_iod (const CreaseLandmarks *landmarks)
{
  CreasePoint r, l;

  g_return_val_if_fail (landmarks != NULL, 0.0);

  r = crease_landmarks_centroid (landmarks, crease_ibug_right_eye, 6);
  l = crease_landmarks_centroid (landmarks, crease_ibug_left_eye, 6);
  return hypot (l.x - r.x, l.y - r.y);
}

void
crease_points_bounds (const CreasePoint *points, int n, double *x0, double *y0, double *x1,
                      double *y1)
{
  *x0 = *y0 = INFINITY;
  *x1 = *y1 = -INFINITY;
  for (int i = 0; i < n; i++)
    {
      *x0 = MIN (*x0, points[i].x);
      *y0 = MIN (*y0, points[i].y);
      *x1 = MAX (*x1, points[i].x);
      *y1 = MAX (*y1, points[i].y);
    }
}

gboolean
crease_point_in_polygon (const CreasePoint *poly, int n, double x, double y)
{
  gboolean in = FALSE;

  for (int i = 0, j = n - 1; i < n; j = i++)
    if ((poly[i].y > y) != (poly[j].y > y)
        && x < (poly[j].x - poly[i].x) * (y - poly[i].y) / (poly[j].y - poly[i].y) + poly[i].x)
      in = !in;
  return in;
}

void
crease_polygon_foreach (const CreasePoint *in, int n_in, const CreasePoint *out, int n_out,
                        int x0, int y0, int x1, int y1, CreasePixelFunc func, gpointer data)
{
  double lx, ly, hx, hy;

  if (n_in <= 0)
    return;
  crease_points_bounds (in, n_in, &lx, &ly, &hx, &hy);
  for (int y = MAX (y0, (int) floor (ly)); y <= MIN (y1 - 1, (int) ceil (hy)); y++)
    for (int x = MAX (x0, (int) floor (lx)); x <= MIN (x1 - 1, (int) ceil (hx)); x++)
      if (crease_point_in_polygon (in, n_in, x, y)
          && (out == NULL || !crease_point_in_polygon (out, n_out, x, y)))
        func (x, y, data);
}

/* Mouth width + opening + corner lift, over the inter-ocular distance. */
static double
mouth_expression (const CreaseLandmarks *l)
{
  const CreasePoint *p = l->points;
  double iod = crease_landmarks_iod (l);
  double width = hypot (p[54].x - p[48].x, p[54].y - p[48].y);
  double opening = hypot (p[66].x - p[62].x, p[66].y - p[62].y);
  double lift = (p[51].y + p[57].y) / 2 - (p[48].y + p[54].y) / 2;

  return (width + opening + lift) / iod;
}

double
crease_landmarks_expression_gain (const CreaseLandmarks *neutral, const CreaseLandmarks *expression)
{
  g_return_val_if_fail (neutral != NULL && expression != NULL, NAN);
  return mouth_expression (expression) - mouth_expression (neutral);
}
