/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The application: command line, the first window (the start page, the demo, or the
 * photos given). */
#include "config.h"

#include <glib/gi18n.h>

#include "crease-application.h"
#include "crease-autosave.h"
#include "crease-palette.h"
#include "crease-preferences-dialog.h"
#include "crease-window.h"
#include "crease-window-project.h"

struct _CreaseApplication {
  GtkApplication parent_instance;
  gboolean demo;                  /* --demo: the first window opens the built-in demo */
};

G_DEFINE_FINAL_TYPE (CreaseApplication, crease_application, GTK_TYPE_APPLICATION)

static int
crease_application_handle_local_options (GApplication *app, GVariantDict *options)
{
  if (g_variant_dict_contains (options, "version"))
    {
      g_print ("crease %s\n", PACKAGE_VERSION);
      return 0;
    }
  CREASE_APPLICATION (app)->demo = g_variant_dict_contains (options, "demo");
  return -1;
}

/* Region colours from the preferences, for the windows made from now on. */
static void
apply_region_colors (void)
{
  GSettingsSchemaSource *source = g_settings_schema_source_get_default ();
  g_autoptr (GSettingsSchema) schema = source
    ? g_settings_schema_source_lookup (source, APPLICATION_ID, TRUE) : NULL;
  g_autoptr (GSettings) settings = schema ? g_settings_new (APPLICATION_ID) : NULL;
  g_auto (GStrv) colors = settings ? g_settings_get_strv (settings, "overlay-colors") : NULL;

  for (int r = 1; colors && colors[r - 1] && r <= 8; r++)
    {
      GdkRGBA c;

      if (gdk_rgba_parse (&c, colors[r - 1]))
        crease_region_color_set (r, &c);
    }
}

/* A window for each copy an earlier run left behind (it crashed with unsaved changes),
 * the first in @window (NULL: none), each offering its own: a crash of one window loses
 * no other's. A further window offers its copy over the start page: restored, the copy
 * opens alone. */
static void
offer_recoveries (GApplication *app, CreaseWindow *window)
{
  if (window != NULL && !crease_window_offer_recovery (window))
    return;
  while (crease_autosave_orphan_exists ())
    {
      window = crease_window_new (GTK_APPLICATION (app));
      gtk_window_present (GTK_WINDOW (window));
      if (!crease_window_offer_recovery (window))
        break;
    }
}

static void
crease_application_activate (GApplication *app)
{
  GtkWindow *active = gtk_application_get_active_window (GTK_APPLICATION (app));
  CreaseWindow *window;

  /* `crease` again while it runs: its window comes forward (the GNOME way). */
  if (active != NULL)
    {
      gtk_window_present (active);
      return;
    }
  apply_region_colors ();
  window = crease_window_new (GTK_APPLICATION (app));
  gtk_window_present (GTK_WINDOW (window));
  /* Without photos the start page shows: New from photos, Open, the demo. */
  if (CREASE_APPLICATION (app)->demo)
    crease_window_load_demo (window);
  offer_recoveries (app, window);
}

static void
crease_application_open (GApplication *app, GFile **files, int n_files, const char *hint)
{
  CreaseWindow *window;

  apply_region_colors ();
  window = crease_window_new (GTK_APPLICATION (app));
  gtk_window_present (GTK_WINDOW (window));
  crease_window_open_given (window, files, n_files);
  /* Each copy in a window of its own: the photos' first run says what it repaired in
   * theirs, a second later, and that message replaced the offer before it was read. */
  offer_recoveries (app, NULL);
}

static void
about_activated (GSimpleAction *action, GVariant *param, gpointer data)
{
  GtkApplication *app = data;
  static const char *authors[] = { "The Crease authors", NULL };
  static const char *method[] = {
    "Xie, Shen, Yang, Hou: Lighting Difference based Wrinkle Mapping for Expression Synthesis (DaWF)",
    "Liu, Shan, Zhang: Expressive expression mapping with ratio images, SIGGRAPH 2001 (ERI)",
    NULL
  };
  static const char *photos[] = {
    "DeBruine, Jones: Face Research Lab London Set, CC BY 4.0 https://doi.org/10.6084/m9.figshare.5047666.v5",
    "The built-in demo: its faces 136 (neutral, smiling) onto 002, with regions painted for Crease (CC BY 4.0)",
    NULL
  };
  GtkWindow *parent = gtk_application_get_active_window (app);
  GtkWidget *about = gtk_about_dialog_new ();

  gtk_window_set_transient_for (GTK_WINDOW (about), parent);
  gtk_window_set_modal (GTK_WINDOW (about), TRUE);
  g_object_set (about,
                "program-name", "Crease",
                "logo-icon-name", APPLICATION_ID,
                "version", PACKAGE_VERSION,
                "comments", _("Map a facial expression and its wrinkles from one "
                              "person's photos onto another's (DaWF)"),
                "license-type", GTK_LICENSE_GPL_3_0,
                "authors", authors,
                /* Translators: put your name here, one per line. */
                "translator-credits", _("translator-credits"),
                NULL);
  gtk_about_dialog_add_credit_section (GTK_ABOUT_DIALOG (about), _("Method"), method);
  gtk_about_dialog_add_credit_section (GTK_ABOUT_DIALOG (about), _("Demo and test photos"), photos);
  gtk_window_present (GTK_WINDOW (about));
}

static void
preferences_activated (GSimpleAction *action, GVariant *param, gpointer data)
{
  GtkWindow *parent = gtk_application_get_active_window (GTK_APPLICATION (data));
  GSettings *settings = CREASE_IS_WINDOW (parent)
                        ? crease_window_get_settings (CREASE_WINDOW (parent)) : NULL;

  if (settings == NULL)
    {
      if (CREASE_IS_WINDOW (parent))
        crease_window_show_message (CREASE_WINDOW (parent),
                                    _("Preferences need the org.crease.Crease settings schema, "
                                      "which is not installed (run `meson install`, or set "
                                      "GSETTINGS_SCHEMA_DIR to the build’s data folder)"),
                                    TRUE);
      return;
    }
  gtk_window_present (GTK_WINDOW (crease_preferences_dialog_new (parent, settings)));
}

static void
quit_activated (GSimpleAction *action, GVariant *param, gpointer data)
{
  GList *windows = g_list_copy (gtk_application_get_windows (GTK_APPLICATION (data)));

  for (GList *l = windows; l != NULL; l = l->next)
    g_object_ref (l->data);

  /* Each window asks about its unsaved changes; the application ends with the last. */
  for (GList *l = windows; l != NULL; l = l->next)
    gtk_window_close (GTK_WINDOW (l->data));
  g_list_free_full (windows, g_object_unref);
}

static void
crease_application_startup (GApplication *app)
{
  static const GActionEntry entries[] = {
    { .name = "about", .activate = about_activated },
    { .name = "preferences", .activate = preferences_activated },
    { .name = "quit", .activate = quit_activated },
  };
  static const char *quit_accels[] = { "<Control>q", NULL };
  static const char *preferences_accels[] = { "<Control>comma", NULL };
  g_autoptr (GtkCssProvider) css = gtk_css_provider_new ();

  G_APPLICATION_CLASS (crease_application_parent_class)->startup (app);

  g_action_map_add_action_entries (G_ACTION_MAP (app), entries, G_N_ELEMENTS (entries), app);
  gtk_application_set_accels_for_action (GTK_APPLICATION (app), "app.quit", quit_accels);
  gtk_application_set_accels_for_action (GTK_APPLICATION (app), "app.preferences",
                                         preferences_accels);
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
    { "version", 0, 0, G_OPTION_ARG_NONE, NULL, N_("Print the version and quit"), NULL },
    { "demo", 0, 0, G_OPTION_ARG_NONE, NULL, N_("Open the built-in demo"), NULL },
    { NULL }
  };

  g_application_add_main_option_entries (G_APPLICATION (self), options);
  g_application_set_option_context_parameter_string (G_APPLICATION (self),
                                                     _("[SOURCE-NEUTRAL [SOURCE-EXPRESSION [TARGET-NEUTRAL]]]"));
}

CreaseApplication *
crease_application_new (void)
{
  /* Unique: a second `crease FILE` opens a window in the instance already running. */
  return g_object_new (CREASE_TYPE_APPLICATION,
                       "application-id", APPLICATION_ID,
                       "flags", G_APPLICATION_HANDLES_OPEN,
                       "resource-base-path", "/org/crease/Crease",
                       NULL);
}
