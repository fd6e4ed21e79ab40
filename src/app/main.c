/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The entry point of the crease editor. */
#include "config.h"

#include "crease-application.h"
#include "crease-locale.h"

int
main (int argc, char **argv)
{
  g_autoptr (CreaseApplication) app = NULL;

  crease_locale_init ();

  app = crease_application_new ();
  return g_application_run (G_APPLICATION (app), argc, argv);
}
