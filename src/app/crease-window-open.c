/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Opening photos in the window: file chooser, drops, command line; landmarks and region
 * map beside a photo. */
#include "config.h"

#include <glib/gi18n.h>
#include <string.h>

#include "crease-demo.h"
#include "crease-error.h"
#include "crease-window-private.h"

static CreaseLandmarks *
load_landmarks_beside (const char *path, GError **error)
{
  g_autofree char *pts = crease_path_beside (path, ".pts");

  if (!g_file_test (pts, G_FILE_TEST_EXISTS))
    return NULL;
  return crease_landmarks_load (pts, error);
}

/* A region map IMAGE.labels.png beside a source expression photo is its map. */
static void
load_labels_beside (CreaseWindow *self, const char *path)
{
  g_autofree char *file = crease_path_beside (path, ".labels.png");
  g_autoptr (CreaseLabels) labels = NULL;
  g_autoptr (GError) error = NULL;

  if (!g_file_test (file, G_FILE_TEST_EXISTS))
    return;
  labels = crease_labels_load (file, &error);
  if (labels == NULL || !crease_document_set_labels (self->doc, labels, &error))
    {
      g_autofree char *text = g_strdup_printf (_("The region map beside the photo was not used: %s"),
                                               error->message);

      crease_window_show_message (self, text, TRUE);
    }
}

static void
say (CreaseWindow *self, GString *errors, const char *text)
{
  if (errors)
    g_string_append_printf (errors, "%s%s", errors->len ? "\n" : "", text);
  else
    crease_window_show_message (self, text, TRUE);
}

/* A sound photo opens even when the landmarks beside it are broken: without them, and
 * said with what to do (after the photo went in, so that the run's own check, which
 * knows less, does not take its place). */
static void
say_bad_pts (CreaseWindow *self, CreaseRole role, const GError *error, GString *errors)
{
  g_autofree char *text = g_strdup_printf (_("The %s photo is open without landmarks: the "
                                             "landmark file beside it was not read (%s). "
                                             "Detect them (Ctrl+D) or place them with three "
                                             "clicks in its view; or correct that landmark file "
                                             "and open the photo again."),
                                           _(crease_role_name (role)), error->message);

  say (self, errors, text);
}

/* A photo read from its file, with the landmarks beside it: what put_photo() puts in. */
typedef struct {
  GFile *file;
  CreaseImage *image;
  CreaseLandmarks *landmarks;
  GError *error, *pts_error;
  gboolean local;                 /* FALSE: @error says only local files open */
} Photo;

static void
photo_free (Photo *photo)
{
  g_object_unref (photo->file);
  g_clear_pointer (&photo->image, crease_image_unref);
  g_clear_pointer (&photo->landmarks, crease_landmarks_free);
  g_clear_error (&photo->error);
  g_clear_error (&photo->pts_error);
  g_free (photo);
}

static Photo *
read_photo (GFile *file)
{
  Photo *photo = g_new0 (Photo, 1);
  g_autofree char *path = g_file_get_path (file);

  photo->file = g_object_ref (file);
  photo->local = path != NULL;
  if (path == NULL)
    g_set_error_literal (&photo->error, G_IO_ERROR, G_IO_ERROR_NOT_SUPPORTED,
                         _("Only local files can be opened"));
  else
    photo->image = crease_image_load_rgb8 (path, &photo->error);
  if (photo->image != NULL)
    photo->landmarks = load_landmarks_beside (path, &photo->pts_error);
  return photo;
}

static void
say_not_opened (CreaseWindow *self, CreaseRole role, const Photo *photo, const GError *error,
                GString *errors)
{
  g_autofree char *text = NULL;

  if (!photo->local)
    text = g_strdup (error->message);
  else
    text = g_strdup_printf (_("Could not open the %s photo: %s"), _(crease_role_name (role)),
                            error->message);
  say (self, errors, text);
}

/* Puts a photo read into the document with the landmarks beside it; on failure the
 * document is untouched and the reason goes to @errors (nullable: shown at once). */
static gboolean
put_photo (CreaseWindow *self, CreaseRole role, Photo *photo, GString *errors, gboolean labels)
{
  g_autofree char *path = g_file_get_path (photo->file);
  g_autoptr (GError) error = photo->error ? g_error_copy (photo->error) : NULL;

  /* Said before the photo goes in, so that what its run reports (a size mismatch) wins. */
  if (photo->image != NULL && photo->pts_error == NULL)
    {
      if (photo->landmarks == NULL)
        crease_window_show_message (self, _("No landmarks beside this photo: detect them (Ctrl+D) "
                                            "or place them with three clicks in its view, then "
                                            "drag them into place (or, if the three photos are "
                                            "already on one grid, turn on Aligned Photos in the "
                                            "main menu)"), FALSE);
      else if (!crease_message_bar_is_error (self->message_bar))
        _crease_window_hide_message (self);   /* an error about another photo stays */
    }
  /* The photo and the map beside it are one undo step. */
  crease_document_begin_group (self->doc);
  if (photo->image != NULL
      && crease_document_set_photo (self->doc, role, photo->image, photo->landmarks, path, &error)
      && role == CREASE_ROLE_SE && labels)
    load_labels_beside (self, path);
  crease_document_end_group (self->doc);
  if (error == NULL && photo->image->warning != NULL)
    say (self, errors, photo->image->warning);
  if (error != NULL)
    {
      say_not_opened (self, role, photo, error, errors);
      return FALSE;
    }
  if (photo->pts_error != NULL)
    say_bad_pts (self, role, photo->pts_error, errors);
  return TRUE;
}

static gboolean
open_photo (CreaseWindow *self, CreaseRole role, GFile *file, GString *errors, gboolean labels)
{
  Photo *photo = read_photo (file);
  gboolean ok = put_photo (self, role, photo, errors, labels);

  photo_free (photo);
  return ok;
}

void
crease_window_open_files (CreaseWindow *self, GFile **files, int n_files)
{
  g_autoptr (GString) errors = g_string_new (NULL);
  gboolean fresh = !crease_document_can_undo (self->doc) && !crease_document_can_redo (self->doc)
                   && !_crease_window_is_modified (self);

  /* One failure does not stop the others; the reasons are shown together. */
  crease_document_begin_group (self->doc);
  for (int i = 0; i < n_files && i < 3; i++)
    open_photo (self, i, files[i], errors, TRUE);
  crease_document_end_group (self->doc);
  /* Photos given to a new window are where the user starts, like the demo: nothing made
   * yet to save or to ask about (Ctrl+Z still goes back to the start page). */
  if (fresh)
    _crease_window_mark_unchanged (self);
  if (errors->len > 0)
    crease_window_show_message (self, errors->str, TRUE);
}

static gboolean
is_project (GFile *file)
{
  g_autofree char *name = g_file_get_basename (file);

  return name != NULL && g_str_has_suffix (name, ".crease");
}

/* A project among @files opens alone, in place of the document once its unsaved changes
 * are asked about; with other files, the window says so. TRUE when one was there. */
static gboolean
open_project_among (CreaseWindow *self, GFile **files, int n_files)
{
  for (int i = 0; i < n_files; i++)
    {
      g_autofree char *path = NULL, *name = NULL, *text = NULL;

      if (!is_project (files[i]))
        continue;
      path = g_file_get_path (files[i]);
      if (n_files == 1 && path != NULL)
        _crease_window_open_project_asking (self, path);
      else if (path == NULL)
        crease_window_show_message (self, _("Only local files can be opened"), TRUE);
      else
        {
          name = g_file_get_basename (files[i]);
          text = g_strdup_printf (_("“%s” is a Crease project: it opens alone, without "
                                    "photos beside it"), name);
          crease_window_show_message (self, text, TRUE);
        }
      return TRUE;
    }
  return FALSE;
}

void
crease_window_open_given (CreaseWindow *self, GFile **files, int n_files)
{
  if (!open_project_among (self, files, n_files))
    crease_window_open_files (self, files, n_files);
}

static GPtrArray *
dropped_files (const GValue *value)
{
  GPtrArray *files = g_ptr_array_new ();

  for (GSList *l = g_value_get_boxed (value); l != NULL; l = l->next)
    g_ptr_array_add (files, l->data);
  return files;
}

static void
on_chooser_response (GtkNativeDialog *dialog, int response, CreaseWindow *self)
{
  CreaseRole role = GPOINTER_TO_INT (g_object_get_data (G_OBJECT (dialog), "role"));

  if (response == GTK_RESPONSE_ACCEPT)
    {
      g_autoptr (GFile) file = gtk_file_chooser_get_file (GTK_FILE_CHOOSER (dialog));

      _crease_window_remember_folder (self, file);
      open_photo (self, role, file, NULL, TRUE);
    }
  gtk_native_dialog_destroy (dialog);
  g_object_unref (dialog);
  g_object_unref (self);
}

void
_crease_window_action_open_photo (GtkWidget *widget, const char *name, GVariant *param)
{
  CreaseWindow *self = CREASE_WINDOW (widget);
  int role = g_variant_get_int32 (param);
  g_autofree char *title = NULL;
  GtkFileChooserNative *chooser;
  g_autoptr (GtkFileFilter) filter = gtk_file_filter_new ();

  if (role < 0 || role > 2)
    return;
  title = g_strdup_printf (_("Open the %s photo"), _(crease_role_name (role)));
  chooser = gtk_file_chooser_native_new (title, GTK_WINDOW (self), GTK_FILE_CHOOSER_ACTION_OPEN,
                                         _("_Open"), _("_Cancel"));
  gtk_file_filter_set_name (filter, _("Images"));
  gtk_file_filter_add_pixbuf_formats (filter);
  gtk_file_chooser_add_filter (GTK_FILE_CHOOSER (chooser), filter);
  g_object_set_data (G_OBJECT (chooser), "role", GINT_TO_POINTER (role));
  _crease_window_chooser_start (self, chooser);
  g_signal_connect (chooser, "response", G_CALLBACK (on_chooser_response), g_object_ref (self));
  gtk_native_dialog_show (GTK_NATIVE_DIALOG (chooser));
}

/* --- New project: one chooser per role, in order --- */

/* The photos chosen for a new project replace the document: asked about first. */
static void
new_from_chosen (CreaseWindow *self)
{
  g_autoptr (GPtrArray) photos = g_steal_pointer (&self->new_files);
  g_autoptr (GString) errors = g_string_new (NULL);
  GSettings *settings = crease_window_get_settings (self);
  CreaseInputs empty;

  if (photos == NULL || photos->len != 3)
    return;
  crease_inputs_init (&empty);
  if (settings)
    empty.params.d0 = g_settings_get_double (settings, "default-d0");
  g_object_set (self, "aligned", FALSE, NULL);
  _crease_window_hide_message (self);
  crease_window_load_inputs (self, &empty);
  crease_inputs_clear (&empty);
  /* A new project starts with no regions, even with a map beside the photo. */
  crease_document_begin_group (self->doc);
  for (guint i = 0; i < 3; i++)
    put_photo (self, i, photos->pdata[i], errors, FALSE);
  crease_document_end_group (self->doc);
  _crease_window_detect_missing (self);
  if (errors->len > 0)
    crease_window_show_message (self, errors->str, TRUE);
}

static void ask_new_photo (CreaseWindow *self, GPtrArray *chosen);

/* The photos chosen for a new project, read before the document is offered to be dropped:
 * NULL when one does not open (a broken file, landmarks beside it that do not fit), said,
 * and the document left as it was. */
static GPtrArray *
read_new_photos (CreaseWindow *self, GPtrArray *chosen)
{
  g_autoptr (GPtrArray) photos = g_ptr_array_new_with_free_func ((GDestroyNotify) photo_free);
  g_autoptr (GString) errors = g_string_new (NULL);

  for (guint i = 0; i < chosen->len; i++)
    {
      Photo *photo = read_photo (chosen->pdata[i]);

      g_ptr_array_add (photos, photo);
      if (photo->error == NULL && photo->landmarks != NULL)
        crease_landmarks_check (photo->landmarks, photo->image->width, photo->image->height,
                                _(crease_role_name (i)), &photo->error);
      if (photo->error != NULL)
        say_not_opened (self, i, photo, photo->error, errors);
    }
  if (errors->len == 0)
    return g_steal_pointer (&photos);
  g_string_prepend (errors, _("No new project was started, the document is as it was:\n"));
  crease_window_show_message (self, errors->str, TRUE);
  return NULL;
}

/* A region map (IMAGE.labels.png) is no photo: said, and the same role asked again. */
static gboolean
is_region_map (CreaseWindow *self, GFile *file)
{
  g_autofree char *name = g_file_get_basename (file);
  g_autofree char *text = NULL;

  if (name == NULL || !g_str_has_suffix (name, ".labels.png"))
    return FALSE;
  text = g_strdup_printf (_("%s is a region map, not a photo: choose a photo (a new project "
                            "starts without regions; Import Region Map in the main menu "
                            "brings one in)."), name);
  crease_window_show_message (self, text, TRUE);
  return TRUE;
}

static void
on_new_response (GtkNativeDialog *dialog, int response, CreaseWindow *self)
{
  GPtrArray *chosen = g_object_get_data (G_OBJECT (dialog), "chosen");

  if (response == GTK_RESPONSE_ACCEPT)
    {
      GFile *file = gtk_file_chooser_get_file (GTK_FILE_CHOOSER (dialog));

      _crease_window_remember_folder (self, file);
      if (is_region_map (self, file))
        g_object_unref (file);
      else
        g_ptr_array_add (chosen, file);
      /* Nothing is dropped before the three are chosen and the changes asked about. */
      if (chosen->len < 3)
        ask_new_photo (self, chosen);
      else
        {
          g_clear_pointer (&self->new_files, g_ptr_array_unref);
          self->new_files = read_new_photos (self, chosen);
          if (self->new_files != NULL)
            _crease_window_confirm_discard (self, new_from_chosen);
        }
    }
  gtk_native_dialog_destroy (dialog);
  g_object_unref (dialog);
  g_object_unref (self);
}

static GtkFileFilter *
image_filter (void)
{
  GtkFileFilter *filter = gtk_file_filter_new ();

  gtk_file_filter_set_name (filter, _("Images"));
  gtk_file_filter_add_pixbuf_formats (filter);
  return filter;
}

/* The chooser for the next role's photo after @chosen: each role is the user's own
 * choice, never a file's name. */
static void
ask_new_photo (CreaseWindow *self, GPtrArray *chosen)
{
  int role = chosen->len;
  g_autoptr (GtkFileFilter) filter = image_filter ();
  g_autofree char *title = g_strdup_printf (_("New project, photo %d of 3: the %s photo"),
                                            role + 1, _(crease_role_name (role)));
  GtkFileChooserNative *chooser;

  chooser = gtk_file_chooser_native_new (title, GTK_WINDOW (self), GTK_FILE_CHOOSER_ACTION_OPEN,
                                         _("_Open"), _("_Cancel"));
  gtk_file_chooser_add_filter (GTK_FILE_CHOOSER (chooser), filter);
  g_object_set_data_full (G_OBJECT (chooser), "chosen", g_ptr_array_ref (chosen),
                          (GDestroyNotify) g_ptr_array_unref);
  _crease_window_chooser_start (self, chooser);
  g_signal_connect (chooser, "response", G_CALLBACK (on_new_response), g_object_ref (self));
  gtk_native_dialog_show (GTK_NATIVE_DIALOG (chooser));
}

void
_crease_window_action_new_project (GtkWidget *widget, const char *name, GVariant *param)
{
  g_autoptr (GPtrArray) chosen = g_ptr_array_new_with_free_func (g_object_unref);

  ask_new_photo (CREASE_WINDOW (widget), chosen);
}

gboolean
_crease_window_on_drop (GtkDropTarget *target, const GValue *value, double x, double y, CreaseWindow *self)
{
  GtkWidget *canvas = gtk_event_controller_get_widget (GTK_EVENT_CONTROLLER (target));
  int role = GPOINTER_TO_INT (g_object_get_data (G_OBJECT (canvas), "role"));
  g_autoptr (GPtrArray) files = dropped_files (value);
  g_autoptr (GString) errors = g_string_new (NULL);

  if (open_project_among (self, (GFile **) files->pdata, (int) files->len))
    return TRUE;
  /* Several files fill this view and the ones after it. */
  crease_document_begin_group (self->doc);
  for (guint i = 0; i < files->len && role < 3; i++, role++)
    open_photo (self, role, files->pdata[i], errors, TRUE);
  crease_document_end_group (self->doc);
  if (errors->len > 0)
    crease_window_show_message (self, errors->str, TRUE);
  return TRUE;
}

/* The start page, which hides the views, takes files as the command line does. */
gboolean
_crease_window_on_start_drop (GtkDropTarget *target, const GValue *value, double x, double y,
                              CreaseWindow *self)
{
  g_autoptr (GPtrArray) files = dropped_files (value);

  crease_window_open_given (self, (GFile **) files->pdata, (int) files->len);
  return TRUE;
}

/* A saved demo names no photo: its photos are the photo demo's (a map of their size) or
 * generated again, at the size of its map. */
gboolean
_crease_window_fill_demo (const CreaseProject *project, CreaseInputs *inputs,
                          GPtrArray *problems, const char *path)
{
  CreaseInputs demo;
  int size = project->labels ? project->labels->width : 512;
  g_autoptr (GError) error = NULL;

  crease_inputs_init (&demo);
  if (project->labels && project->labels->height != size)
    size = 512;
  /* A map of the photo demo's size was painted on its photos; the drawn demo is 512. */
  if (size == CREASE_DEMO_PHOTOS_SIZE ? !crease_demo_photos (&demo, &error)
      : !crease_demo_generate (CLAMP (size, 256, 4096), &demo, &error))
    {
      g_ptr_array_add (problems, g_steal_pointer (&error));
      crease_inputs_clear (&demo);
      return FALSE;
    }
  for (int role = 0; role < 3; role++)
    {
      const CreaseImage *image = demo.image[role];

      inputs->image[role] = crease_image_ref (demo.image[role]);
      g_clear_pointer (&inputs->landmarks[role], crease_landmarks_free);
      if (project->landmarks[role] == NULL)
        continue;
      if (crease_landmarks_check (project->landmarks[role], image->width, image->height,
                                  _(crease_role_name (role)), &error))
        inputs->landmarks[role] = crease_landmarks_copy (project->landmarks[role]);
      else
        {
          g_prefix_error (&error, "%s: ", path);
          g_ptr_array_add (problems, g_steal_pointer (&error));
        }
    }
  g_clear_pointer (&inputs->labels, crease_labels_free);
  if (project->labels && project->labels->width == demo.image[CREASE_ROLE_SE]->width
      && project->labels->height == demo.image[CREASE_ROLE_SE]->height)
    inputs->labels = crease_labels_copy (project->labels);
  inputs->params = project->params;
  crease_inputs_clear (&demo);
  return TRUE;
}
