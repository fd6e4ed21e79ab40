/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The entry point of the crease editor. */
#include "config.h"

#include <glib/gi18n.h>
#include <locale.h>

#include "crease-application.h"

int
main (int argc, char **argv)
{
  g_autoptr (CreaseApplication) app = NULL;

  setlocale (LC_ALL, "");
  /* CREASE_LOCALEDIR: the build's translations, for running uninstalled (the GUI test). */
  bindtextdomain (GETTEXT_PACKAGE, g_getenv ("CREASE_LOCALEDIR") ? g_getenv ("CREASE_LOCALEDIR")
                                                                 : LOCALEDIR);
  bind_textdomain_codeset (GETTEXT_PACKAGE, "UTF-8");
  textdomain (GETTEXT_PACKAGE);

  app = crease_application_new ();
  return g_application_run (G_APPLICATION (app), argc, argv);
}
