/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The application: command line, the first window (the demo, or the photos given). */
#include "config.h"

#include <glib/gi18n.h>

#include "crease-application.h"
#include "crease-bench.h"
#include "crease-window.h"

struct _CreaseApplication {
  GtkApplication parent_instance;
  gboolean bench;
};

G_DEFINE_FINAL_TYPE (CreaseApplication, crease_application, GTK_TYPE_APPLICATION)

static int
crease_application_handle_local_options (GApplication *app, GVariantDict *options)
{
  CreaseApplication *self = CREASE_APPLICATION (app);

  if (g_variant_dict_contains (options, "version"))
    {
      g_print ("crease %s\n", PACKAGE_VERSION);
      return 0;
    }
  self->bench = g_variant_dict_contains (options, "bench-responsiveness");
  return -1;
}

static void
crease_application_activate (GApplication *app)
{
  CreaseApplication *self = CREASE_APPLICATION (app);
  CreaseWindow *window = crease_window_new (GTK_APPLICATION (app));

  gtk_window_present (GTK_WINDOW (window));
  if (self->bench)
    crease_bench_start (window);
  else
    crease_window_load_demo (window);
}

static void
crease_application_open (GApplication *app, GFile **files, int n_files, const char *hint)
{
  CreaseWindow *window = crease_window_new (GTK_APPLICATION (app));

  gtk_window_present (GTK_WINDOW (window));
  crease_window_open_files (window, files, n_files);
}

static void
about_activated (GSimpleAction *action, GVariant *param, gpointer data)
{
  GtkApplication *app = data;
  static const char *authors[] = { "The Crease authors", NULL };

  gtk_show_about_dialog (gtk_application_get_active_window (app),
                         "program-name", "Crease",
                         "logo-icon-name", APPLICATION_ID,
                         "version", PACKAGE_VERSION,
                         "comments", _("Map a facial expression and its wrinkles from one "
                                       "person's photos onto another's (DaWF)"),
                         "license-type", GTK_LICENSE_GPL_3_0,
                         "authors", authors,
                         NULL);
}

static void
quit_activated (GSimpleAction *action, GVariant *param, gpointer data)
{
  g_application_quit (G_APPLICATION (data));
}

static void
crease_application_startup (GApplication *app)
{
  static const GActionEntry entries[] = {
    { .name = "about", .activate = about_activated },
    { .name = "quit", .activate = quit_activated },
  };
  static const char *quit_accels[] = { "<Control>q", NULL };
  g_autoptr (GtkCssProvider) css = gtk_css_provider_new ();

  G_APPLICATION_CLASS (crease_application_parent_class)->startup (app);

  g_action_map_add_action_entries (G_ACTION_MAP (app), entries, G_N_ELEMENTS (entries), app);
  gtk_application_set_accels_for_action (GTK_APPLICATION (app), "app.quit", quit_accels);
  gtk_css_provider_load_from_resource (css, "/org/crease/Crease/style.css");
  gtk_style_context_add_provider_for_display (gdk_display_get_default (),
                                              GTK_STYLE_PROVIDER (css),
                                              GTK_STYLE_PROVIDER_PRIORITY_APPLICATION);
}

static void
crease_application_class_init (CreaseApplicationClass *klass)
{
  GApplicationClass *app_class = G_APPLICATION_CLASS (klass);

  app_class->handle_local_options = crease_application_handle_local_options;
  app_class->activate = crease_application_activate;
  app_class->open = crease_application_open;
  app_class->startup = crease_application_startup;
}

static void
crease_application_init (CreaseApplication *self)
{
  static const GOptionEntry options[] = {
    { "bench-responsiveness", 0, 0, G_OPTION_ARG_NONE, NULL,
      N_("Measure the time from a landmark move to the new result on screen, and main-loop "
         "stalls, on the 136 -> 002 pair from CREASE_FACES_DIR; print the figures and quit"),
      NULL },
    { "version", 0, 0, G_OPTION_ARG_NONE, NULL, N_("Print the version and quit"), NULL },
    { NULL }
  };

  g_application_add_main_option_entries (G_APPLICATION (self), options);
  g_application_set_option_context_parameter_string (G_APPLICATION (self),
                                                     _("[SOURCE-NEUTRAL [SOURCE-EXPRESSION [TARGET-NEUTRAL]]]"));
}

CreaseApplication *
crease_application_new (void)
{
  /* Non-unique: tests, benchmarks and a user's session each get their own instance. */
  return g_object_new (CREASE_TYPE_APPLICATION,
                       "application-id", APPLICATION_ID,
                       "flags", G_APPLICATION_HANDLES_OPEN | G_APPLICATION_NON_UNIQUE,
                       "resource-base-path", "/org/crease/Crease",
                       NULL);
}
