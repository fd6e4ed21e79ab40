/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Helpers shared by the unit tests. */
#include "config.h"

#include <string.h>

#include "test-util.h"

CreaseLandmarks *
load_face (const char *relative)
{
  const char *dir = g_getenv ("CREASE_FACES_DIR");
  g_autofree char *path = NULL;
  g_autoptr (GError) error = NULL;
  CreaseLandmarks *l;

  if (dir == NULL)
    return NULL;
  path = g_build_filename (dir, relative, NULL);
  if (!g_file_test (path, G_FILE_TEST_EXISTS))
    return NULL;
  l = crease_landmarks_load (path, &error);
  g_assert_no_error (error);
  return l;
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
