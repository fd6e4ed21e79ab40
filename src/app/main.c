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
  bindtextdomain (GETTEXT_PACKAGE, LOCALEDIR);
  bind_textdomain_codeset (GETTEXT_PACKAGE, "UTF-8");
  textdomain (GETTEXT_PACKAGE);

  app = crease_application_new ();
  return g_application_run (G_APPLICATION (app), argc, argv);
}
