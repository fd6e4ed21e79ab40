/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Input files checked before they are read: regular files only, size limits, JSON depth. */
#include "config.h"

#include <glib/gi18n-lib.h>

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "crease-error.h"
#include "crease-file.h"

const char *
crease_file_kind (const GStatBuf *st)
{
  if (S_ISREG (st->st_mode))
    return NULL;
  if (S_ISDIR (st->st_mode))
    return "a directory";
  if (S_ISFIFO (st->st_mode))
    return "a named pipe (FIFO)";
  if (S_ISCHR (st->st_mode) || S_ISBLK (st->st_mode))
    return "a device";
  if (S_ISSOCK (st->st_mode))
    return "a socket";
  return "not a regular file";
}

int
crease_file_open (const char *path, const char *what, GStatBuf *st, GError **error)
{
  g_autofree char *name = g_filename_display_name (path);
  int fd = g_open (path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY, 0);
  const char *kind;

  if (fd < 0)
    {
      int saved = errno;

      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot read %s %s: %s"), what, name,
                   g_strerror (saved));
      return -1;
    }
  if (fstat (fd, st) != 0)
    {
      int saved = errno;

      g_close (fd, NULL);
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot read %s %s: %s"), what, name,
                   g_strerror (saved));
      return -1;
    }
  kind = crease_file_kind (st);
  if (kind != NULL)
    {
      g_close (fd, NULL);
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO,
                   _("Cannot read %s %s: it is %s, not a file: give a regular file"), what,
                   name, kind);
      return -1;
    }
  return fd;
}

gboolean
crease_file_check_regular (const char *path, const char *what, GStatBuf *st, GError **error)
{
  GStatBuf local;
  int fd;

  g_return_val_if_fail (path != NULL && what != NULL, FALSE);

  fd = crease_file_open (path, what, st != NULL ? st : &local, error);
  if (fd < 0)
    return FALSE;
  g_close (fd, NULL);
  return TRUE;
}

gboolean
crease_file_read_fd (int fd, const GStatBuf *st, const char *path, const char *what,
                     gsize max_bytes, char **contents, gsize *len, GError **error)
{
  g_autofree char *name = g_filename_display_name (path);
  g_autofree char *buf = NULL;
  gsize size, got = 0;

  g_return_val_if_fail (fd >= 0 && st != NULL && contents != NULL && len != NULL, FALSE);

  if (st->st_size < 0 || (guint64) st->st_size > max_bytes)
    {
      g_autofree char *limit = g_format_size_full (max_bytes, G_FORMAT_SIZE_IEC_UNITS);
      /* Numbers as text: a format macro would cut the string xgettext sees. */
      g_autofree char *bytes = g_strdup_printf ("%" G_GINT64_FORMAT, (gint64) st->st_size);
      g_autofree char *max = g_strdup_printf ("%" G_GSIZE_FORMAT, max_bytes);

      /* In bytes: one byte over a round limit must not read as equal to it. */
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_TOO_LARGE,
                   _("Cannot read %s %s: it is %s bytes, over the limit of %s bytes (%s) for %s"),
                   what, name, bytes, max, limit, what);
      return FALSE;
    }
  size = st->st_size;
  buf = g_try_malloc (size + 1);
  if (buf == NULL)
    {
      g_set_error (error, CREASE_ERROR, CREASE_ERROR_FAILED,
                   _("Not enough memory to read %s %s (%.3g MB)"), what, name, size / 1e6);
      return FALSE;
    }
  /* Read at most the size fstat gave: a file that grows meanwhile is read to that. */
  while (got < size)
    {
      gssize n = pread (fd, buf + got, size - got, got);

      if (n < 0 && errno == EINTR)
        continue;
      if (n < 0)
        {
          int saved = errno;

          g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot read %s %s: %s"), what,
                       name, g_strerror (saved));
          return FALSE;
        }
      if (n == 0)
        break;
      got += n;
    }
  buf[got] = '\0';
  *contents = g_steal_pointer (&buf);
  *len = got;
  return TRUE;
}

gboolean
crease_file_read (const char *path, const char *what, gsize max_bytes, char **contents,
                  gsize *len, GError **error)
{
  GStatBuf st;
  gboolean ok;
  int fd;

  g_return_val_if_fail (path != NULL && contents != NULL && len != NULL, FALSE);

  fd = crease_file_open (path, what, &st, error);
  if (fd < 0)
    return FALSE;
  ok = crease_file_read_fd (fd, &st, path, what, max_bytes, contents, len, error);
  g_close (fd, NULL);
  return ok;
}

/* Where the token at @i that json-glib's scanner skips whole (a string in either quote
 * style, a comment) ends: the index of its last byte, or @len when it runs to the end.
 * Its scanner (GScanner, as json-glib configures it) reads "…" with backslash escapes,
 * '…' without, and a comment from a slash to the next slash. A slash-star comment is the
 * same token whenever it holds no slash; json-glib 1.6 ends it at the first slash even
 * when it does (then reading the brackets after that slash as values), so the check must
 * too. A NUL byte ends the text. */
static gsize
skipped_token_end (const char *text, gsize len, gsize i)
{
  char c = text[i];

  if (c == '"')
    {
      for (i++; i < len && text[i] != '\0'; i++)
        if (text[i] == '\\')
          i++;
        else if (text[i] == '"')
          return i;
      return len;
    }
  if (c == '\'')
    {
      const char *end = memchr (text + i + 1, '\'', len - i - 1);

      return end != NULL ? (gsize) (end - text) : len;
    }
  {
    const char *end = memchr (text + i + 1, '/', len - i - 1);

    return end != NULL ? (gsize) (end - text) : len;
  }
}

int
crease_json_depth (const char *text, gsize len, int limit)
{
  int depth = 0, deepest = 0;

  for (gsize i = 0; i < len; i++)
    {
      char c = text[i];

      if (c == '\0')
        break;
      if (c == '"' || c == '\'' || c == '/')
        i = skipped_token_end (text, len, i);
      else if (c == '[' || c == '{')
        {
          if (++depth > deepest)
            deepest = depth;
          if (deepest > limit)
            return limit + 1;
        }
      else if ((c == ']' || c == '}') && depth > 0)
        depth--;
    }
  return deepest;
}

gboolean
crease_file_write (const char *path, const void *data, gsize len, GError **error)
{
  g_autoptr (GError) local = NULL;

  if (!g_file_set_contents (path, data, len, &local))
    {
      g_autofree char *name = g_filename_display_name (path);

      g_set_error (error, CREASE_ERROR, CREASE_ERROR_IO, _("Cannot write %s: %s"), name,
                   local->message);
      return FALSE;
    }
  return TRUE;
}
