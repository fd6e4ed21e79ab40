/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The editor for the GUI tests: the real application, each window writing its state file. */
#include "config.h"

#include <glib/gi18n.h>
#include <execinfo.h>
#include <locale.h>
#include <stdio.h>
#include <string.h>

#include "crease-application.h"
#include "crease-landmark-tool.h"
#include "crease-message-bar.h"
#include "crease-regions.h"
#include "crease-repair.h"
#include "crease-side-panel.h"
#include "crease-window.h"
#include "crease-test-editor.h"

/* With CREASE_TEST_STATE=PATH the first window writes PATH, the n-th PATH.n, a key=value
 * file after each frame painted since something the test waits for happened: a result
 * or a refusal, the message, the title, a proposal, a detection (and once the side panel
 * shows the last result's figures, which follow its first frame). It holds view
 * geometries and transforms (for the test to aim its pointer events), landmarks, the
 * region map's pixel counts and the CorD label, and of the last result shown its te
 * landmarks, mesh quality, repairs and repaired input landmarks ("used.sn" ...). Everything is read from the window's
 * public properties and signals, the document, and its widgets (by name, buildable id
 * or action); pixels are for the test to read from a screenshot.
 * CREASE_LOCALEDIR: the build's translations (the zh_CN test).
 * CREASE_TEST_PREVIEW_REDUCTION=N: the window's "preview-reduction" (a check that the
 * full-size test fails on a reduced preview).
 * CREASE_TEST_DROP_START=PATH[:PATH...]: once the first window's start page is on screen,
 * the files are dropped on it through its GtkDropTarget (Xvfb has no drag source to drag
 * them from); without a drop target there it says so on stderr, and the page stays.
 * CREASE_TEST_DROP_VIEW=VIEW=PATH: the same on the view named VIEW (sn, se, tn), once
 * PATH exists (the test makes it when the document is as it wants). */

static const char *view_names[CREASE_N_ROLES] = { "sn", "se", "tn", "te" };

typedef struct {
  char *path;
  gboolean due;
  CreaseLandmarks *te;            /* of the last result shown */
  int inverted;                   /* its mesh quality and repairs (doc/algorithm.md §9) */
  double min_angle;
  char *repairs;
  CreaseLandmarks *used[3];       /* its input landmarks with the repairs applied */
  char *detected;                 /* what the last detection said */
  char *question;                 /* the texts of a question over the window, or "" */
  char *dialog;                   /* what Export Animation shows, or "" */
  char *dialog_fields;            /* where its fields are, as the poll saw them */
  guint question_poll;
} Hook;

static void
hook_free (gpointer data)
{
  Hook *hook = data;

  g_free (hook->path);
  g_clear_pointer (&hook->te, crease_landmarks_free);
  g_free (hook->repairs);
  for (int r = 0; r < 3; r++)
    g_clear_pointer (&hook->used[r], crease_landmarks_free);
  g_free (hook->detected);
  g_free (hook->question);
  g_free (hook->dialog);
  g_free (hook->dialog_fields);
  g_clear_handle_id (&hook->question_poll, g_source_remove);
  g_free (hook);
}

/* --- The state file --- */

static void
append_landmarks (GString *s, const char *key, const CreaseLandmarks *lm)
{
  if (lm == NULL)
    return;
  g_string_append_printf (s, "landmarks.%s=", key);
  for (int i = 0; i < lm->n; i++)
    g_string_append_printf (s, "%s%.3f,%.3f", i ? "," : "", lm->points[i].x, lm->points[i].y);
  g_string_append_c (s, '\n');
}

/* Pixel counts of labels 1..8: the test sees the region map change without pixels. */
static void
append_labels (GString *s, const CreaseLabels *labels)
{
  gsize counts[CREASE_MAX_REGIONS] = { 0 };

  if (labels != NULL)
    crease_labels_histogram (labels, counts);
  g_string_append (s, "labels=");
  for (int r = 1; r <= CREASE_DOCUMENT_MAX_REGIONS; r++)
    g_string_append_printf (s, "%s%" G_GSIZE_FORMAT, r > 1 ? "," : "", counts[r]);
  g_string_append_c (s, '\n');
}

/* Surface coordinates: the window's origin plus its (CSD) surface offset. */
/* The Accept or Discard button of a proposal, once its banner is in place. */
static void
append_suggestion_button (GString *s, const char *key, const char *action, GtkWidget *window,
                          int suggested)
{
  GtkWidget *button = find (window, by_action, action);
  GtkWidget *banner = button ? gtk_widget_get_ancestor (button, GTK_TYPE_REVEALER) : NULL;

  if (suggested > 0 && banner && gtk_revealer_get_child_revealed (GTK_REVEALER (banner)))
    append_bounds (s, key, button, window);
}

/* Where the keys go (the view with the focus, "" for none, and the focus widget's type),
 * the side panel's first λ field and its check button, the λ set in the document, and
 * the side panel's "Updated …" line. */
static void
append_keys (GString *s, CreaseWindow *window, CreaseDocument *doc)
{
  GtkWidget *w = GTK_WIDGET (window);
  GtkWidget *focus = gtk_root_get_focus (GTK_ROOT (window));
  GtkWidget *updated = find (w, by_id, "updated");
  const char *view = "";

  for (int r = 0; r < CREASE_N_ROLES; r++)
    if (focus != NULL && focus == find (w, by_name, view_names[r]))
      view = view_names[r];
  append_line (s, "focus_view", view);
  append_line (s, "focus_type", focus ? G_OBJECT_TYPE_NAME (focus) : "");
  append_bounds (s, "button.lambda_set1", find (w, by_name, "lambda-set-1"), w);
  append_bounds (s, "entry.lambda1", find (w, by_name, "lambda-1"), w);
  g_string_append_printf (s, "lambda1=%.3f\n", crease_document_get_params (doc)->lambda_override[1]);
  append_line (s, "updated", updated ? gtk_label_get_text (GTK_LABEL (updated)) : "");
  {
    GtkWidget *range = find (w, by_id, "range_warning");

    append_line (s, "range_warning", range && gtk_widget_get_visible (range)
                                     ? gtk_label_get_text (GTK_LABEL (range)) : "");
  }
  /* What each photo's view asks for (the three placement clicks), "" for nothing. */
  for (int r = 0; r < 3; r++)
    {
      g_autofree char *key = g_strconcat ("prompt.", view_names[r], NULL);

      append_line (s, key, crease_landmark_tool_get_prompt (crease_window_get_landmark_tool (window, r)));
    }
}

static void
append_dialog (GString *s, CreaseWindow *window, Hook *hook)
{
  g_autofree char *fields = dialog_fields (window);

  append_line (s, "dialog", hook->dialog);
  g_string_append (s, fields);
}

/* What must not overlap: each view's title, the message bar while shown, and what the
 * views drew last where (crease_canvas_mark: the picture, the zoom level, the fold's hint,
 * Diff's colour bar), in window surface coordinates. */
static void
append_layout (GString *s, CreaseWindow *window)
{
  static const char *marks[] = { "picture", "zoom", "fold", "colour-bar" };
  GtkWidget *w = GTK_WIDGET (window);
  GtkWidget *bar = find (w, by_id, "message_bar");
  double sx = 0, sy = 0;

  gtk_native_get_surface_transform (GTK_NATIVE (window), &sx, &sy);
  {
    GtkWidget *swap = find (w, by_id, "swap_sources");

    if (swap && gtk_widget_get_mapped (swap))
      append_bounds (s, "button.swap_sources", swap, w);
  }
  if (bar && crease_message_bar_get_revealed (CREASE_MESSAGE_BAR (bar)))
    append_bounds (s, "box.message_bar", bar, w);
  for (int r = 0; r < CREASE_N_ROLES; r++)
    {
      g_autofree char *frame_id = g_strconcat (view_names[r], "_frame", NULL);
      g_autofree char *key = g_strconcat ("box.title.", view_names[r], NULL);
      GtkWidget *frame = find (w, by_id, frame_id);
      GtkWidget *canvas = find (w, by_name, view_names[r]);
      graphene_rect_t c;

      GtkWidget *title = frame ? find (frame, by_shown_label, "view-title") : NULL;
      g_autofree char *text_key = g_strconcat ("title.", view_names[r], NULL);

      g_autofree char *enlarge_key = g_strconcat ("button.enlarge.", view_names[r], NULL);

      append_bounds (s, key, title, w);
      append_line (s, text_key, title ? gtk_label_get_text (GTK_LABEL (title)) : "");
      append_bounds (s, enlarge_key, frame ? find (frame, by_action, "win.enlarge") : NULL, w);
      if (canvas == NULL || !gtk_widget_compute_bounds (canvas, w, &c))
        continue;
      for (guint k = 0; k < G_N_ELEMENTS (marks); k++)
        {
          graphene_rect_t m;

          if (crease_canvas_get_mark (CREASE_CANVAS (canvas), marks[k], &m))
            g_string_append_printf (s, "mark.%s.%s=%.1f,%.1f,%.1f,%.1f\n", view_names[r], marks[k],
                                    c.origin.x + sx + m.origin.x, c.origin.y + sy + m.origin.y,
                                    m.size.width, m.size.height);
        }
    }
}

static gboolean
by_side_panel (GtkWidget *widget, const char *unused)
{
  return CREASE_IS_SIDE_PANEL (widget);
}

/* The CorD of each method ("cord.eri=0.8012"), the two methods compared
 * ("compare=dawf,eri"), the document's geometry ("geometry=tent") and where their
 * drop-downs are. */
static void
append_compare (GString *s, GtkWidget *w, CreaseDocument *doc)
{
  static const char *methods[] = { "dawf", "eri", "vtc", "md" };
  GtkWidget *panel = find (w, by_side_panel, NULL);
  g_autofree char *compare = NULL;

  for (guint m = 0; m < G_N_ELEMENTS (methods); m++)
    {
      g_autofree char *id = g_strconcat ("cord_", methods[m], NULL);
      g_autofree char *key = g_strconcat ("cord.", methods[m], NULL);
      GtkWidget *label = find (w, by_id, id);

      append_line (s, key, label ? gtk_label_get_text (GTK_LABEL (label)) : "");
    }
  if (panel != NULL)
    g_object_get (panel, "compare", &compare, NULL);
  append_line (s, "compare", compare);
  append_bounds (s, "button.compare_first", find (w, by_id, "compare_first"), w);
  append_bounds (s, "button.compare_second", find (w, by_id, "compare_second"), w);
  append_line (s, "geometry", crease_geometry_name (crease_document_get_params (doc)->geometry));
  append_bounds (s, "button.geometry", find (w, by_id, "geometry"), w);
  append_drop_down_items (s, "geometry.items", find (w, by_id, "geometry"));
}

/* Each region row's λ field as it reads ("0.98 ↓" where the dip lowered λ, doc/algorithm.md
 * §5) and its tooltip, "" for none. */
static void
append_lowered (GString *s, GtkWidget *w)
{
  for (int r = 1; r <= CREASE_DOCUMENT_MAX_REGIONS; r++)
    {
      g_autofree char *name = g_strdup_printf ("lambda-%d", r);
      g_autofree char *key = g_strdup_printf ("lambda_text.%d", r);
      g_autofree char *tip_key = g_strdup_printf ("lambda_tip.%d", r);
      GtkWidget *spin = find (w, by_name, name);

      append_line (s, key, spin ? gtk_editable_get_text (GTK_EDITABLE (spin)) : "");
      append_line (s, tip_key, spin ? gtk_widget_get_tooltip_text (spin) : "");
    }
  {
    GtkWidget *table = find (w, by_id, "region_cords");
    g_autofree char *rows = g_strdup (table ? gtk_label_get_text (GTK_LABEL (table)) : "");

    g_strdelimit (rows, "\n", '|');   /* the region table, its rows apart */
    append_line (s, "region_table", rows);
  }
}

/* The renderer GTK chose: GSK_RENDERER=gl falls back to cairo, silently, when no GL
 * context can be made; a test of the GL path checks it is not so. */
static void
append_renderer (GString *s, GtkWidget *w)
{
  GskRenderer *renderer = gtk_native_get_renderer (GTK_NATIVE (w));

  g_string_append_printf (s, "renderer=%s\n",
                          renderer ? G_OBJECT_TYPE_NAME (renderer) : "none");
}

static void
write_state (CreaseWindow *window, Hook *hook)
{
  GtkWidget *w = GTK_WIDGET (window);
  CreaseDocument *doc = crease_window_get_document (window);
  GtkWidget *cord = find (w, by_id, "cord_dawf");
  GtkWidget *action = find (w, by_name, "message_action");
  GtkWidget *start = find (w, by_id, "start_page");
  g_autofree char *message = NULL;
  g_autofree char *stale = NULL;
  guint64 generation = 0;
  gboolean busy = FALSE, detecting = FALSE, mouth = FALSE;
  int suggested = 0;
  GString *s = g_string_new (NULL);
  g_autoptr (GError) error = NULL;

  g_object_get (window, "result-generation", &generation, "busy", &busy, "message", &message,
                "suggested-regions", &suggested, "detecting", &detecting, "stale", &stale,
                "mouth-overlay", &mouth, NULL);
  g_string_append_printf (s, "generation=%" G_GUINT64_FORMAT "\n", generation);
  g_string_append_printf (s, "busy=%d\n", busy);
  g_string_append_printf (s, "revision=%" G_GUINT64_FORMAT "\n", crease_document_get_revision (doc));
  append_line (s, "cord_label", cord ? gtk_label_get_text (GTK_LABEL (cord)) : "");
  append_line (s, "message", message);
  /* Why the result shown is out of date ("" when it is current); its figures dimmed. */
  append_line (s, "stale", stale ? stale : "");
  g_string_append_printf (s, "cord_dim=%d\n",
                          cord && gtk_widget_has_css_class (cord, "dim-label"));
  g_string_append_printf (s, "start_page=%d\n", start && gtk_widget_get_visible (start));
  g_string_append_printf (s, "side_panel_sensitive=%d\n",
                          gtk_widget_get_sensitive (find (w, by_id, "side_panel")));
  /* The four views on screen: the start page replaces them. */
  g_string_append_printf (s, "views_mapped=%d\n",
                          gtk_widget_get_mapped (find (w, by_id, "view_grid")));
  append_compare (s, w, doc);
  append_lowered (s, w);
  append_line (s, "title", gtk_window_get_title (GTK_WINDOW (window)));
  if (start && gtk_widget_get_visible (start))
    {
      append_bounds (s, "button.start_demo", find (start, by_action, "win.open-demo"), w);
      append_bounds (s, "button.start_new", find (start, by_action, "win.new-project"), w);
      append_bounds (s, "button.start_recent", find (start, by_action, "win.open-recent"), w);
    }
  {
    GtkWidget *menu = find (w, by_id, "detect_menu");
    g_autofree char *label = g_strdup (menu ? gtk_menu_button_get_label (GTK_MENU_BUTTON (menu)) : "");
    GString *plain = g_string_new (NULL);

    for (const char *c = label; c && *c; c++)   /* without the mnemonic's underscore */
      if (*c != '_')
        g_string_append_c (plain, *c);
    append_line (s, "detect_menu", plain->str);
    g_string_free (plain, TRUE);
  }
  /* What the header bar shows of it (its title label), "" when it shows none. */
  {
    GtkWidget *bar = gtk_window_get_titlebar (GTK_WINDOW (window));
    GtkWidget *label = bar ? find (bar, by_shown_label, "title") : NULL;

    append_line (s, "header_title", label ? gtk_label_get_text (GTK_LABEL (label)) : "");
  }
  if (action && gtk_widget_get_visible (action) && *message != '\0')
    {
      append_bounds (s, "button.message_action", action, w);
      /* Insensitive while its action is disabled (Apply Repairs of a reduced preview). */
      g_string_append_printf (s, "button.message_action.sensitive=%d\n",
                              gtk_widget_is_sensitive (action));
    }
  g_string_append_printf (s, "suggested=%d\n", suggested);
  g_string_append_printf (s, "detect_busy=%d\n", detecting);
  /* The filled mouth outlined on the result; the two check buttons that govern it. */
  g_string_append_printf (s, "mouth_overlay=%d\n", mouth);
  append_bounds (s, "button.mouth_check", find (w, by_id, "mouth_check"), w);
  append_bounds (s, "button.mouth_on_result", find (w, by_id, "mouth_on_result"), w);
  /* The intensity slider and the d0 field, and their values in the document. */
  append_bounds (s, "scale.intensity", find (w, by_id, "intensity"), w);
  append_bounds (s, "spin.d0", find (w, by_id, "d0"), w);
  g_string_append_printf (s, "param.intensity=%.3f\nparam.d0=%.3f\n",
                          crease_document_get_params (doc)->intensity,
                          crease_document_get_params (doc)->d0);
  append_line (s, "detect_message", hook->detected);
  append_line (s, "question", hook->question);
  append_labels (s, crease_document_get_labels (doc));
  append_suggestion_button (s, "button.accept", "win.accept-suggestion", w, suggested);
  append_suggestion_button (s, "button.discard", "win.discard-suggestion", w, suggested);
  append_keys (s, window, doc);
  append_timeline (s, w);
  append_sequence (s, w);
  append_dialog (s, window, hook);
  append_layout (s, window);
  append_renderer (s, w);
  g_string_append_printf (s, "window_width=%d\nwindow_height=%d\n", gtk_widget_get_width (w),
                          gtk_widget_get_height (w));
  for (int r = 0; r < CREASE_N_ROLES; r++)
    {
      CreaseCanvas *canvas = CREASE_CANVAS (find (w, by_name, view_names[r]));
      const CreaseViewTransform *vt = crease_canvas_get_transform (canvas);
      g_autofree char *key = g_strconcat ("view.", view_names[r], NULL);

      if (append_bounds (s, key, GTK_WIDGET (canvas), w))
        g_string_append_printf (s, "transform.%s=%.6f,%.3f,%.3f\n", view_names[r], vt->scale,
                                vt->offset_x, vt->offset_y);
    }
  for (int r = 0; r < 3; r++)
    append_landmarks (s, view_names[r], crease_document_get_landmarks (doc, r));
  append_landmarks (s, "te", hook->te);
  if (hook->te != NULL)
    {
      g_string_append_printf (s, "result.inverted=%d\nresult.min_angle=%.3f\n", hook->inverted,
                              hook->min_angle);
      append_line (s, "result.repairs", hook->repairs);
      for (int r = 0; r < 3; r++)
        {
          g_autofree char *key = g_strconcat ("used.", view_names[r], NULL);
          append_landmarks (s, key, hook->used[r]);
        }
    }

  if (!g_file_set_contents (hook->path, s->str, s->len, &error))
    g_warning ("Cannot write the test state %s: %s", hook->path, error->message);
  g_string_free (s, TRUE);
}

static void
on_after_paint (GdkFrameClock *clock, CreaseWindow *window)
{
  Hook *hook = g_object_get_data (G_OBJECT (window), "crease-test-hook");

  gboolean pending = FALSE;

  if (hook == NULL || !hook->due)
    return;
  /* A result's figures follow its first frame: the state waits for them, so that the
   * panel it gives always agrees with the result. */
  g_object_get (window, "figures-pending", &pending, NULL);
  if (pending)
    return;
  hook->due = FALSE;
  write_state (window, hook);
}

/* Something happened: the state is written after the next frame, which shows it (none
 * before the window's first frame: it is not on screen yet). */
static void
mark_due (CreaseWindow *window)
{
  Hook *hook = g_object_get_data (G_OBJECT (window), "crease-test-hook");

  hook->due = TRUE;
  gtk_widget_queue_draw (GTK_WIDGET (window));
}

static void
on_realize (CreaseWindow *window, Hook *hook)
{
  /* Disconnected with the window; the clock outlives no window it paints. */
  g_signal_connect_object (gtk_widget_get_frame_clock (GTK_WIDGET (window)), "after-paint",
                           G_CALLBACK (on_after_paint), window, 0);
  /* The first frame is written too: a window on its start page waits for nothing. */
  hook->due = TRUE;
}

static void
on_result_shown (CreaseWindow *window, guint64 generation, CreaseResult *result, Hook *hook)
{
  g_clear_pointer (&hook->te, crease_landmarks_free);
  g_clear_pointer (&hook->repairs, g_free);
  if (result->landmarks_te)
    hook->te = crease_landmarks_copy (result->landmarks_te);
  hook->inverted = result->mesh_inverted;
  hook->min_angle = result->mesh_min_angle_deg;
  hook->repairs = crease_repairs_summary (result->repairs);
  for (int r = 0; r < 3; r++)
    {
      g_clear_pointer (&hook->used[r], crease_landmarks_free);
      if (result->landmarks_used[r])
        hook->used[r] = crease_landmarks_copy (result->landmarks_used[r]);
    }
  mark_due (window);
}

static void
on_landmarks_detected (CreaseWindow *window, const char *summary, Hook *hook)
{
  g_free (hook->detected);
  hook->detected = g_strdup (summary);
  mark_due (window);
}

/* The primary and secondary texts of a message dialog shown over @window ("" when none):
 * a dialog is a toplevel of its own, with no signal on the window, so it is looked for. */
static char *
question_text (CreaseWindow *window)
{
  GList *all = gtk_window_list_toplevels ();
  char *text = NULL;

  for (GList *l = all; l != NULL && text == NULL; l = l->next)
    if (GTK_IS_MESSAGE_DIALOG (l->data) && gtk_widget_get_mapped (l->data)
        && gtk_window_get_transient_for (l->data) == GTK_WINDOW (window))
      {
        g_autofree char *primary = NULL, *secondary = NULL;

        g_object_get (l->data, "text", &primary, "secondary-text", &secondary, NULL);
        text = g_strdup_printf ("%s | %s", primary ? primary : "", secondary ? secondary : "");
      }
  g_list_free (all);
  return text ? text : g_strdup ("");
}

static gboolean
poll_question (gpointer data)
{
  CreaseWindow *window = data;
  Hook *hook = g_object_get_data (G_OBJECT (window), "crease-test-hook");
  g_autofree char *text = question_text (window);
  g_autofree char *dialog = dialog_text (window);
  g_autofree char *fields = dialog_fields (window);

  if (g_strcmp0 (text, hook->question) != 0)
    {
      g_free (hook->question);
      hook->question = g_steal_pointer (&text);
      mark_due (window);
    }
  if (g_strcmp0 (dialog, hook->dialog) != 0)
    {
      g_free (hook->dialog);
      hook->dialog = g_steal_pointer (&dialog);
      mark_due (window);
    }
  /* The dialog lays itself out on its own frame clock, often after the frame of the
   * window that wrote its new text: its fields moved (the progress bar shown or hidden)
   * are written again, else a click aims at where a button was. */
  if (g_strcmp0 (fields, hook->dialog_fields) != 0)
    {
      g_free (hook->dialog_fields);
      hook->dialog_fields = g_steal_pointer (&fields);
      mark_due (window);
    }
  return G_SOURCE_CONTINUE;
}

/* The proposal's buttons are aimed at once their banner has slid in. */
static void
watch_revealers (GtkWidget *widget, CreaseWindow *window)
{
  if (GTK_IS_REVEALER (widget))
    g_signal_connect_object (widget, "notify::child-revealed", G_CALLBACK (mark_due), window,
                             G_CONNECT_SWAPPED);
  for (GtkWidget *c = gtk_widget_get_first_child (widget); c; c = gtk_widget_get_next_sibling (c))
    watch_revealers (c, window);
}

/* Keys change what the state holds without a signal of their own (zoom, focus, the
 * keyboard brush): written after each. */
static void
on_key_released (GtkEventControllerKey *keys, guint keyval, guint keycode,
                 GdkModifierType state, CreaseWindow *window)
{
  mark_due (window);
}

static GtkDropTarget *
drop_target_of (GtkWidget *widget)
{
  g_autoptr (GListModel) controllers = gtk_widget_observe_controllers (widget);

  for (guint i = 0; i < g_list_model_get_n_items (controllers); i++)
    {
      g_autoptr (GObject) controller = g_list_model_get_item (controllers, i);

      if (GTK_IS_DROP_TARGET (controller))
        return GTK_DROP_TARGET (controller);
    }
  return NULL;
}

/* Drops the files @paths (separated by G_SEARCHPATH_SEPARATOR) on @widget through its
 * GtkDropTarget, as a drag would end; FALSE when it has none. */
static gboolean
drop_files (GtkWidget *widget, const char *paths)
{
  GtkDropTarget *target = drop_target_of (widget);
  g_auto (GStrv) each = g_strsplit (paths, G_SEARCHPATH_SEPARATOR_S, -1);
  GValue value = G_VALUE_INIT;
  GSList *files = NULL;
  gboolean done = FALSE;

  if (target == NULL)
    return FALSE;
  for (int i = (int) g_strv_length (each) - 1; i >= 0; i--)
    files = g_slist_prepend (files, g_file_new_for_path (each[i]));
  g_value_init (&value, GDK_TYPE_FILE_LIST);
  g_value_take_boxed (&value, files);
  g_signal_emit_by_name (target, "drop", &value, 10.0, 10.0, &done);
  g_value_unset (&value);
  return TRUE;
}

static gboolean
drop_on_start (gpointer data)
{
  GtkWidget *start = find (GTK_WIDGET (data), by_id, "start_page");

  if (start == NULL || !gtk_widget_get_mapped (start))
    return G_SOURCE_CONTINUE;
  if (!drop_files (start, g_getenv ("CREASE_TEST_DROP_START")))
    g_printerr ("crease-test-editor: the start page takes no drop\n");
  return G_SOURCE_REMOVE;
}

/* CREASE_TEST_DROP_VIEW=VIEW=PATH: PATH dropped on VIEW once both are there. */
static gboolean
drop_on_view (gpointer data)
{
  g_auto (GStrv) parts = g_strsplit (g_getenv ("CREASE_TEST_DROP_VIEW"), "=", 2);
  GtkWidget *view = find (GTK_WIDGET (data), by_name, parts[0]);

  if (view == NULL || !gtk_widget_get_mapped (view) || parts[1] == NULL
      || !g_file_test (parts[1], G_FILE_TEST_EXISTS))
    return G_SOURCE_CONTINUE;
  if (!drop_files (view, parts[1]))
    g_printerr ("crease-test-editor: the %s view takes no drop\n", parts[0]);
  return G_SOURCE_REMOVE;
}

static void
on_window_added (GtkApplication *app, GtkWindow *window, gpointer data)
{
  static const char *watched[] = {
    "notify::result-generation", "notify::busy", "notify::message", "notify::title",
    "notify::suggested-regions", "notify::detecting", "notify::stale",
    "notify::mouth-overlay", "notify::figures-pending",
  };
  static int n_windows;
  const char *path = g_getenv ("CREASE_TEST_STATE");
  Hook *hook;

  if (!CREASE_IS_WINDOW (window) || path == NULL || *path == '\0')
    return;
  if (g_getenv ("CREASE_TEST_PREVIEW_REDUCTION"))
    g_object_set (window, "preview-reduction",
                  CLAMP (atoi (g_getenv ("CREASE_TEST_PREVIEW_REDUCTION")), 1, 8), NULL);
  hook = g_new0 (Hook, 1);
  hook->path = ++n_windows == 1 ? g_strdup (path) : g_strdup_printf ("%s.%d", path, n_windows);
  g_object_set_data_full (G_OBJECT (window), "crease-test-hook", hook, hook_free);
  hook->question = g_strdup ("");
  hook->dialog = g_strdup ("");
  hook->question_poll = g_timeout_add (200, poll_question, window);
  if (n_windows == 1 && g_getenv ("CREASE_TEST_DROP_START"))
    g_timeout_add (200, drop_on_start, window);
  if (n_windows == 1 && g_getenv ("CREASE_TEST_DROP_VIEW"))
    g_timeout_add (200, drop_on_view, window);
  for (guint i = 0; i < G_N_ELEMENTS (watched); i++)
    g_signal_connect (window, watched[i], G_CALLBACK (mark_due), NULL);
  g_signal_connect (window, "realize", G_CALLBACK (on_realize), hook);
  {
    GtkWidget *panel = find (GTK_WIDGET (window), by_side_panel, NULL);

    if (panel != NULL)
      g_signal_connect_object (panel, "notify::compare", G_CALLBACK (mark_due), window,
                               G_CONNECT_SWAPPED);
  }
  /* A document emptied or replaced is written even when no run follows. */
  g_signal_connect_object (crease_window_get_document (CREASE_WINDOW (window)), "changed",
                           G_CALLBACK (mark_due), window, G_CONNECT_SWAPPED);
  g_signal_connect (window, "result-shown", G_CALLBACK (on_result_shown), hook);
  g_signal_connect (window, "landmarks-detected", G_CALLBACK (on_landmarks_detected), hook);
  watch_revealers (GTK_WIDGET (window), CREASE_WINDOW (window));
  {
    GtkWidget *scale = find (GTK_WIDGET (window), by_name, "timeline-scale");
    GtkWidget *label = find (GTK_WIDGET (window), by_name, "timeline-label");

    if (scale && label)
      {
        g_signal_connect_object (scale, "value-changed", G_CALLBACK (mark_due), window,
                                 G_CONNECT_SWAPPED);
        g_signal_connect_object (label, "notify::label", G_CALLBACK (mark_due), window,
                                 G_CONNECT_SWAPPED);
      }
    label = find (GTK_WIDGET (window), by_name, "sequence-label");
    if (label)
      g_signal_connect_object (label, "notify::label", G_CALLBACK (mark_due), window,
                               G_CONNECT_SWAPPED);
  }
  {
    GtkEventController *keys = gtk_event_controller_key_new ();

    gtk_event_controller_set_propagation_phase (keys, GTK_PHASE_CAPTURE);
    g_signal_connect (keys, "key-released", G_CALLBACK (on_key_released), window);
    gtk_widget_add_controller (GTK_WIDGET (window), keys);
    g_signal_connect_swapped (window, "notify::focus-widget", G_CALLBACK (mark_due), window);
  }
}

/* GTK's "Trying to snapshot TYPE ADDRESS without a current allocation" (seen under load,
 * rarely) names only a type and an address: which widget it is and where it sits is
 * written under it, so that one occurrence is enough to find the cause. The warning
 * itself is written as usual, and the tests still fail on it. */
static void
describe_unallocated (const char *message)
{
  const char *at = strstr (message, "snapshot ");
  void *p = NULL;
  char type[128];

  if (at == NULL || sscanf (at, "snapshot %127s %p", type, &p) != 2 || !GTK_IS_WIDGET (p))
    return;
  for (GtkWidget *w = p; w != NULL; w = gtk_widget_get_parent (w))
    {
      const char *id = gtk_buildable_get_buildable_id (GTK_BUILDABLE (w));
      const char *action = GTK_IS_ACTIONABLE (w) ? gtk_actionable_get_action_name (GTK_ACTIONABLE (w)) : NULL;
      const char *label = GTK_IS_BUTTON (w) ? gtk_button_get_label (GTK_BUTTON (w)) : NULL;
      const char *icon = GTK_IS_BUTTON (w) ? gtk_button_get_icon_name (GTK_BUTTON (w)) : NULL;

      g_printerr ("  %s%s%s%s%s%s%s%s%s visible=%d child-visible=%d mapped=%d sensitive=%d %dx%d\n",
                  G_OBJECT_TYPE_NAME (w), id ? " #" : "", id ? id : "",
                  action ? " action=" : "", action ? action : "", label ? " label=" : "",
                  label ? label : "", icon ? " icon=" : "", icon ? icon : "",
                  gtk_widget_get_visible (w), gtk_widget_get_child_visible (w),
                  gtk_widget_get_mapped (w), gtk_widget_get_sensitive (w),
                  gtk_widget_get_width (w), gtk_widget_get_height (w));
    }
}

static GLogWriterOutput
write_log (GLogLevelFlags level, const GLogField *fields, gsize n_fields, gpointer data)
{
  GLogWriterOutput out = g_log_writer_default (level, fields, n_fields, data);
  const char *domain = NULL, *message = NULL;

  for (gsize i = 0; i < n_fields; i++)
    if (g_str_equal (fields[i].key, "GLIB_DOMAIN"))
      domain = fields[i].value;
    else if (g_str_equal (fields[i].key, "MESSAGE"))
      message = fields[i].value;
  if ((level & G_LOG_LEVEL_WARNING) && g_strcmp0 (domain, "Gtk") == 0 && message
      && strstr (message, "without a current allocation"))
    {
      void *frames[48];

      describe_unallocated (message);
      /* Who snapshots it: the frame clock's paint, or something outside it. */
      backtrace_symbols_fd (frames, backtrace (frames, G_N_ELEMENTS (frames)), 2);
    }
  return out;
}

int
main (int argc, char **argv)
{
  g_autoptr (CreaseApplication) app = NULL;
  const char *localedir = g_getenv ("CREASE_LOCALEDIR");

  g_log_set_writer_func (write_log, NULL, NULL);
  setlocale (LC_ALL, "");
  bindtextdomain (GETTEXT_PACKAGE, localedir ? localedir : LOCALEDIR);
  bind_textdomain_codeset (GETTEXT_PACKAGE, "UTF-8");
  textdomain (GETTEXT_PACKAGE);

  app = crease_application_new ();
  g_signal_connect (app, "window-added", G_CALLBACK (on_window_added), NULL);
  return g_application_run (G_APPLICATION (app), argc, argv);
}
