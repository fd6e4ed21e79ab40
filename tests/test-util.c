/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Helpers shared by the unit tests. */
#include "config.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <jpeglib.h>

#include "crease-demo.h"
#include "test-util.h"

static void
require_file (const char *path)
{
  if (!g_file_test (path, G_FILE_TEST_EXISTS))
    g_error ("test fixture %s is missing: the repository's tests/data/faces should hold it "
             "(CREASE_FACES_DIR is %s)", path, g_getenv ("CREASE_FACES_DIR"));
}

const char *
test_faces_dir (void)
{
  const char *dir = g_getenv ("CREASE_FACES_DIR");

  if (dir == NULL || !g_file_test (dir, G_FILE_TEST_IS_DIR))
    g_error ("the test photos are not found: CREASE_FACES_DIR (%s) must name a folder "
             "with neutral/ and smiling/, as tests/meson.build sets it to tests/data/faces",
             dir ? dir : "unset");
  return dir;
}

char *
test_face_path (const char *kind, const char *id, const char *ext)
{
  g_autofree char *name = g_strconcat (id, ext, NULL);
  char *path = g_build_filename (test_faces_dir (), kind, name, NULL);

  require_file (path);
  return path;
}

char *
test_face_file (const char *relative)
{
  char *path = g_build_filename (test_faces_dir (), relative, NULL);

  require_file (path);
  return path;
}

static int
compare_strings (const void *a, const void *b)
{
  return strcmp (*(char *const *) a, *(char *const *) b);
}

char **
test_face_ids (void)
{
  static const char *const required[] = { "002", "030", "119", "136" };
  g_autofree char *neutral = g_build_filename (test_faces_dir (), "neutral", NULL);
  g_autoptr (GError) error = NULL;
  g_autoptr (GDir) dir = g_dir_open (neutral, 0, &error);
  g_autoptr (GPtrArray) ids = g_ptr_array_new ();
  const char *name;

  g_assert_no_error (error);
  while ((name = g_dir_read_name (dir)))
    if (g_str_has_suffix (name, ".jpg"))
      {
        char *id = g_strndup (name, strlen (name) - 4);
        g_autofree char *smiling = g_strconcat (id, ".jpg", NULL);
        g_autofree char *other = g_build_filename (test_faces_dir (), "smiling", smiling, NULL);

        if (g_file_test (other, G_FILE_TEST_EXISTS))
          g_ptr_array_add (ids, id);
        else
          g_free (id);
      }
  qsort (ids->pdata, ids->len, sizeof (char *), compare_strings);
  g_ptr_array_add (ids, NULL);
  for (guint i = 0; i < G_N_ELEMENTS (required); i++)
    if (!g_strv_contains ((const char *const *) ids->pdata, required[i]))
      g_error ("test photos %s/{neutral,smiling}/%s.jpg are missing: the repository's "
               "tests/data/faces holds them", test_faces_dir (), required[i]);
  return (char **) g_ptr_array_free (g_steal_pointer (&ids), FALSE);
}

CreaseLandmarks *
load_face (const char *relative)
{
  g_autofree char *path = test_face_file (relative);
  g_autoptr (GError) error = NULL;
  CreaseLandmarks *l;

  l = crease_landmarks_load (path, &error);
  g_assert_no_error (error);
  return l;
}

CreaseLandmarks *
load_face_repaired (const char *relative, CreaseRepairImage image)
{
  CreaseLandmarks *l = load_face (relative);
  g_autoptr (GError) error = NULL;

  g_assert_true (crease_landmarks_repair (l, TEST_FACE_SIDE, TEST_FACE_SIDE, image, NULL,
                                          &error));
  g_assert_no_error (error);
  return l;
}

void
test_dab (CreaseInputs *in, CreaseLabelsLog *log, double cx, double cy, double radius,
          guint8 value)
{
  CreaseLabels *labels = in->labels;
  int x0 = MAX (0, (int) (cx - radius)), y0 = MAX (0, (int) (cy - radius));
  int x1 = MIN (labels->width - 1, (int) (cx + radius));
  int y1 = MIN (labels->height - 1, (int) (cy + radius));

  if (x0 > x1 || y0 > y1)
    return;
  for (int y = y0; y <= y1; y++)
    for (int x = x0; x <= x1; x++)
      if (hypot (x - cx, y - cy) <= radius)
        labels->data[y * labels->width + x] = value;
  in->labels_stamp = crease_labels_stamp_new ();
  crease_labels_log_add (log, in->labels_stamp, &(CreaseRect) { x0, y0, x1 - x0 + 1, y1 - y0 + 1 });
}

/* ---- a strict RFC 8259 checker: no NaN, Infinity, "1e+22.0", trailing commas ---- */

typedef struct {
  const char *p;
  int depth;
} Strict;

static gboolean strict_value (Strict *s);

static void
strict_space (Strict *s)
{
  while (*s->p == ' ' || *s->p == '\t' || *s->p == '\n' || *s->p == '\r')
    s->p++;
}

static gboolean
strict_digits (Strict *s)
{
  const char *start = s->p;

  while (g_ascii_isdigit (*s->p))
    s->p++;
  return s->p > start;
}

static gboolean
strict_number (Strict *s)
{
  if (*s->p == '-')
    s->p++;
  if (*s->p == '0')
    s->p++;
  else if (!strict_digits (s))
    return FALSE;
  if (*s->p == '.')
    {
      s->p++;
      if (!strict_digits (s))
        return FALSE;
    }
  if (*s->p == 'e' || *s->p == 'E')
    {
      s->p++;
      if (*s->p == '+' || *s->p == '-')
        s->p++;
      if (!strict_digits (s))
        return FALSE;
    }
  /* a number must end where a value may end */
  return *s->p == '\0' || strchr (" \t\n\r,]}", *s->p) != NULL;
}

static gboolean
strict_string (Strict *s)
{
  if (*s->p++ != '"')
    return FALSE;
  while (*s->p != '"')
    {
      if ((guchar) *s->p < 0x20)
        return FALSE;
      if (*s->p++ != '\\')
        continue;
      if (*s->p == 'u')
        {
          for (int k = 1; k <= 4; k++)
            if (!g_ascii_isxdigit (s->p[k]))
              return FALSE;
          s->p += 5;
        }
      else if (*s->p != '\0' && strchr ("\"\\/bfnrt", *s->p) != NULL)
        s->p++;
      else
        return FALSE;
    }
  s->p++;
  return TRUE;
}

static gboolean
strict_literal (Strict *s, const char *word)
{
  if (!g_str_has_prefix (s->p, word))
    return FALSE;
  s->p += strlen (word);
  return TRUE;
}

/* An array (@close ']') or an object (@close '}'), its opening character consumed. */
static gboolean
strict_container (Strict *s, char close)
{
  if (++s->depth > 256)
    return FALSE;
  strict_space (s);
  if (*s->p == close)
    {
      s->p++;
      s->depth--;
      return TRUE;
    }
  for (;;)
    {
      if (close == '}')
        {
          if (!strict_string (s))
            return FALSE;
          strict_space (s);
          if (*s->p++ != ':')
            return FALSE;
        }
      if (!strict_value (s))
        return FALSE;
      strict_space (s);
      if (*s->p == close)
        break;
      if (*s->p++ != ',')
        return FALSE;
      strict_space (s);
    }
  s->p++;
  s->depth--;
  return TRUE;
}

static gboolean
strict_value (Strict *s)
{
  strict_space (s);
  switch (*s->p)
    {
    case '{':
      s->p++;
      return strict_container (s, '}');
    case '[':
      s->p++;
      return strict_container (s, ']');
    case '"':
      return strict_string (s);
    case 't':
      return strict_literal (s, "true");
    case 'f':
      return strict_literal (s, "false");
    case 'n':
      return strict_literal (s, "null");
    default:
      return strict_number (s);
    }
}

gboolean
strict_json_valid (const char *text, gsize *error_offset)
{
  Strict s = { text, 0 };
  gboolean ok = strict_value (&s);

  strict_space (&s);
  ok = ok && *s.p == '\0';
  if (error_offset != NULL)
    *error_offset = s.p - text;
  return ok;
}

void
assert_strict_json (const char *text, const char *what)
{
  gsize at = 0;

  if (!strict_json_valid (text, &at))
    g_error ("%s is not strict JSON at byte %" G_GSIZE_FORMAT ": “%.24s”", what, at, text + at);
}

void
assert_strict_json_file (const char *path)
{
  g_autofree char *text = NULL;
  g_autoptr (GError) error = NULL;

  g_file_get_contents (path, &text, NULL, &error);
  g_assert_no_error (error);
  assert_strict_json (text, path);
}

GBytes *
test_jpeg_progressive (const guint8 *data, gsize len, int scans)
{
  struct jpeg_decompress_struct d;
  struct jpeg_compress_struct c;
  struct jpeg_error_mgr derr, cerr;
  jvirt_barray_ptr *coefs;
  unsigned char *buf = NULL;
  unsigned long size = 0;
  gsize end;
  int found = 0;
  GByteArray *out;

  d.err = jpeg_std_error (&derr);
  jpeg_create_decompress (&d);
  jpeg_mem_src (&d, data, len);
  jpeg_read_header (&d, TRUE);
  coefs = jpeg_read_coefficients (&d);
  c.err = jpeg_std_error (&cerr);
  jpeg_create_compress (&c);
  jpeg_mem_dest (&c, &buf, &size);
  jpeg_copy_critical_parameters (&d, &c);
  jpeg_simple_progression (&c);
  jpeg_write_coefficients (&c, coefs);
  jpeg_finish_compress (&c);
  jpeg_destroy_compress (&c);
  jpeg_finish_decompress (&d);
  jpeg_destroy_decompress (&d);
  end = size;
  /* A marker inside entropy-coded data is always escaped, so FF DA is a scan's start. */
  for (gsize i = 2; scans > 0 && i + 1 < size; i++)
    if (buf[i] == 0xFF && buf[i + 1] == 0xDA && ++found == scans + 1)
      {
        end = i;
        break;
      }
  if (scans > 0 && end == size)
    g_error ("the progressive JPEG has only %d scans, not more than %d", found, scans);
  out = g_byte_array_new ();
  g_byte_array_append (out, buf, end);
  if (end < size)
    g_byte_array_append (out, (const guint8 *) "\xff\xd9", 2);
  free (buf);
  return g_byte_array_free_to_bytes (out);
}

void
test_load_pair (const char *src, const char *dst, gboolean compact, CreaseInputs *in)
{
  const char *kinds[3] = { "neutral", "smiling", "neutral" };
  const char *ids[3] = { src, src, dst };
  g_autofree char *labels = test_face_path ("smiling", src, ".labels.png");
  g_autoptr (GError) error = NULL;

  crease_inputs_init (in);
  for (int i = 0; i < 3; i++)
    {
      g_autofree char *jpg = test_face_path (kinds[i], ids[i], ".jpg");
      g_autofree char *pts = test_face_path (kinds[i], ids[i], ".pts");

      in->image[i] = compact ? crease_image_load_compact (jpg, &error)
                             : crease_image_load (jpg, &error);
      g_assert_no_error (error);
      in->landmarks[i] = crease_landmarks_load (pts, &error);
      g_assert_no_error (error);
    }
  in->labels = crease_labels_load (labels, &error);
  g_assert_no_error (error);
}

CreaseImage *
load_photo (const char *kind, const char *id)
{
  g_autofree char *path = test_face_path (kind, id, ".jpg");
  g_autoptr (GError) error = NULL;
  CreaseImage *image = crease_image_load (path, &error);

  g_assert_no_error (error);
  return image;
}

void
assert_images_same_bytes (const CreaseImage *a, const CreaseImage *b, const char *what)
{
  g_autofree guint8 *row_a = NULL, *row_b = NULL;

  g_assert_nonnull (a);
  g_assert_nonnull (b);
  g_assert_cmpint (a->width, ==, b->width);
  g_assert_cmpint (a->height, ==, b->height);
  row_a = g_malloc (3 * (gsize) a->width);
  row_b = g_malloc (3 * (gsize) a->width);
  for (int y = 0; y < a->height; y++)
    {
      crease_image_get_row (a, y, row_a);
      crease_image_get_row (b, y, row_b);
      if (memcmp (row_a, row_b, 3 * (gsize) a->width) != 0)
        g_error ("%s: row %d differs", what, y);
    }
}

void
assert_images_equal (const CreaseImage *a, const CreaseImage *b)
{
  g_assert_nonnull (a);
  g_assert_nonnull (b);
  g_assert_cmpint (a->width, ==, b->width);
  g_assert_cmpint (a->height, ==, b->height);
  g_assert_cmpint (a->channels, ==, b->channels);
  g_assert_cmpmem (a->data, crease_image_n_pixels (a) * a->channels * sizeof (float),
                   b->data, crease_image_n_pixels (b) * b->channels * sizeof (float));
}

float *
random_plane (GRand *rand, int width, int height, double lo, double hi)
{
  gsize n = (gsize) width * height;
  float *p = g_new (float, n);

  for (gsize i = 0; i < n; i++)
    p[i] = (float) g_rand_double_range (rand, lo, hi);
  return p;
}

void
test_demo_inputs (CreaseInputs *in, int size)
{
  g_autoptr (GError) error = NULL;

  crease_inputs_init (in);
  g_assert_true (crease_demo_generate (size, in, &error));
  g_assert_no_error (error);
}

GBytes *
test_encode_dawf (const CreaseResult *r)
{
  g_autoptr (GError) error = NULL;
  GBytes *png = crease_result_encode (r, r->dawf, "result.png", &error);

  g_assert_no_error (error);
  return png;
}
