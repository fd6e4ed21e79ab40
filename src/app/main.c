/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The entry point of the crease editor. */
#include "config.h"

#include <glib/gi18n.h>
#include <locale.h>

#include "crease-application.h"

/* Run from the build tree (build/src/app/crease), the editor reads the catalogues that
 * build made (build/po/LANG/LC_MESSAGES), so that "LANGUAGE=zh_CN build/src/app/crease"
 * needs nothing else. No build path is compiled in: the tree is found from where the
 * executable is (three levels up, a folder holding build.ninja and po/); an installed
 * editor finds no such folder and reads LOCALEDIR. (transfer full) */
static char *
locale_dir (void)
{
  g_autofree char *exe = g_file_read_link ("/proc/self/exe", NULL);
  g_autofree char *app = exe ? g_path_get_dirname (exe) : NULL;
  g_autofree char *src = app ? g_path_get_dirname (app) : NULL;
  g_autofree char *root = src ? g_path_get_dirname (src) : NULL;
  g_autofree char *ninja = root ? g_build_filename (root, "build.ninja", NULL) : NULL;
  g_autofree char *po = root ? g_build_filename (root, "po", NULL) : NULL;

  if (ninja && g_file_test (ninja, G_FILE_TEST_IS_REGULAR) && g_file_test (po, G_FILE_TEST_IS_DIR))
    return g_steal_pointer (&po);
  return g_strdup (LOCALEDIR);
}

int
main (int argc, char **argv)
{
  g_autoptr (CreaseApplication) app = NULL;
  g_autofree char *localedir = locale_dir ();

  setlocale (LC_ALL, "");
  bindtextdomain (GETTEXT_PACKAGE, localedir);
  bind_textdomain_codeset (GETTEXT_PACKAGE, "UTF-8");
  textdomain (GETTEXT_PACKAGE);

  app = crease_application_new ();
  return g_application_run (G_APPLICATION (app), argc, argv);
}
