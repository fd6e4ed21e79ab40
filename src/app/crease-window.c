/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The main window: four views, header bar actions, tools, the worker and its results. */
#include "config.h"

#include <glib/gi18n.h>
#include <string.h>

#include "crease-brush-tool.h"
#include "crease-demo.h"
#include "crease-error.h"
#include "crease-regions.h"
#include "crease-result-view.h"
#include "crease-side-panel.h"
#include "crease-window-private.h"
#include "crease-worker.h"


G_DEFINE_FINAL_TYPE (CreaseWindow, crease_window, GTK_TYPE_APPLICATION_WINDOW)

enum {
  PROP_0, PROP_TOOL, PROP_RESULT_MODE, PROP_BUSY, PROP_RESULT_GENERATION, PROP_MESSAGE,
  PROP_PREVIEW_REDUCTION, PROP_SUGGESTED_REGIONS, PROP_DETECTING, PROP_ALIGNED,
  PROP_STALE, PROP_MOUTH_OVERLAY, PROP_FIGURES_PENDING, N_PROPS
};
enum { RESULT_SHOWN, LANDMARKS_DETECTED, N_SIGNALS };
static GParamSpec *properties[N_PROPS];
static guint signals[N_SIGNALS];

const char *const _crease_window_view_names[CREASE_N_ROLES] = { "sn", "se", "tn", "te" };

/* --- Messages --- */

/* The repairs' message replaced or hidden by the window, not dismissed by the user, is
 * said again with the next result that has them (an exact one after a refused preview). */
static void
forget_repairs_said (CreaseWindow *self)
{
  if (self->repairs_said && g_strcmp0 (crease_window_get_message (self), self->repairs_said) == 0)
    g_clear_pointer (&self->repairs_said, g_free);
}

void
crease_window_show_message (CreaseWindow *self, const char *message, gboolean error)
{
  forget_repairs_said (self);
  crease_message_bar_show (self->message_bar, message, error);
  self->message_kind = CREASE_MESSAGE_OTHER;
  /* Said again, the same words are news too. */
  g_object_notify_by_pspec (G_OBJECT (self), properties[PROP_MESSAGE]);
}

const char *
crease_window_get_message (CreaseWindow *self)
{
  if (!crease_message_bar_get_revealed (self->message_bar))
    return "";
  return crease_message_bar_get_text (self->message_bar);
}

void
_crease_window_hide_message (CreaseWindow *self)
{
  forget_repairs_said (self);
  crease_message_bar_hide (self->message_bar);
  self->message_kind = CREASE_MESSAGE_OTHER;
}

/* A message about the document's state goes with that state (an undo, a redo, an edit
 * elsewhere): the window's checks say why no run starts, a refusal why no result came. */
void
_crease_window_show_state_message (CreaseWindow *self, const char *text, gboolean error, CreaseMessageKind kind)
{
  crease_window_show_message (self, text, error);
  self->message_kind = kind;
}

static void
hide_state_message (CreaseWindow *self, CreaseMessageKind kind)
{
  if (self->message_kind == kind)
    _crease_window_hide_message (self);
}

/* --- Running the pipeline --- */

/* A drag preview needs no more pixels than the result view shows: the largest power of
 * two (up to 4) by which the photos can shrink and still cover its pixels, allowing the
 * preview to be enlarged up to 1.25 times on screen (a 1350 px result in a 400 px view
 * previews at 338 px: 4 times less work than at 675 px, and softer only while dragging;
 * the exact run on release is full size). The worker lowers it for a small face
 * (crease_reduction_for): a preview never takes an eye distance under 10 px. */
static int
preview_reduction (CreaseWindow *self)
{
  double scale = crease_canvas_get_transform (self->canvas[CREASE_ROLE_TE])->scale;
  int f = 1;

  if (self->preview_reduction > 0)
    return self->preview_reduction;
  while (f < 4 && scale * f * 2 <= 1.25)
    f *= 2;
  return f;
}

/* "mouth-overlay" follows what the result view draws. */
static void
update_mouth_overlay (CreaseWindow *self)
{
  gboolean shown = crease_result_view_mouth_shown (self->result_view);

  if (shown == self->mouth_shown)
    return;
  self->mouth_shown = shown;
  g_object_notify_by_pspec (G_OBJECT (self), properties[PROP_MOUTH_OVERLAY]);
}

/* The filled mouth's outline is asked for in the side panel, and only while the document
 * fills the mouth: clicking the switch off hides it at once, before the run without it. */
static void
apply_mouth (CreaseWindow *self)
{
  const CreaseParams *params = crease_document_get_params (self->doc);

  crease_result_view_set_mouth_visible (self->result_view,
                                        crease_side_panel_get_mouth_on_result (self->side_panel)
                                        && params->mouth != CREASE_MOUTH_TARGET);
  update_mouth_overlay (self);
}

static gboolean
figures_idle (gpointer data)
{
  CreaseWindow *self = data;

  self->figures_source = 0;
  crease_side_panel_show_result (self->side_panel, self->result, self->figures_ms,
                                 self->figures_opened, self->figures_reduction);
  g_object_notify_by_pspec (G_OBJECT (self), properties[PROP_FIGURES_PENDING]);
  return G_SOURCE_REMOVE;
}

/* A result's figures (CorD, λ, when it came) follow its picture, after the frame that
 * paints it (@later): a label changed makes GTK measure the whole window again, which
 * GDK's X11 backend does in the same main-loop iteration, with round trips to the X
 * server (under load they took most of a hand-over; an exact result's, the panel's
 * rows, CorD table and λ marks, about 1 ms of CPU at load 5). A result that came since
 * shows its own instead; one marked out of date shows them first. */
static void
show_figures (CreaseWindow *self, gboolean later, double ms, gboolean opened, int reduction)
{
  self->figures_ms = ms;
  self->figures_opened = opened;
  self->figures_reduction = reduction;
  if (later && self->figures_source == 0)
    {
      self->figures_source = g_idle_add_full (GDK_PRIORITY_REDRAW + 10, figures_idle, self, NULL);
      g_object_notify_by_pspec (G_OBJECT (self), properties[PROP_FIGURES_PENDING]);
    }
  if (!later)
    {
      g_clear_handle_id (&self->figures_source, g_source_remove);
      figures_idle (self);
    }
}

/* The result view and the figures stop claiming to match the document (@reason nullable:
 * they match again). Without a picture, the view says the reason instead. */
void
_crease_window_mark_stale (CreaseWindow *self, const char *reason)
{
  gboolean changed = g_strcmp0 (crease_result_view_get_stale (self->result_view), reason) != 0;

  /* Figures still to come are of the result now out of date: before it is marked so. */
  if (reason != NULL && self->figures_source != 0)
    {
      g_clear_handle_id (&self->figures_source, g_source_remove);
      figures_idle (self);
    }
  crease_result_view_set_stale (self->result_view, reason);
  if (changed)
    g_object_notify_by_pspec (G_OBJECT (self), properties[PROP_STALE]);
  crease_side_panel_set_stale (self->side_panel, reason);
  crease_canvas_set_placeholder (self->canvas[CREASE_ROLE_TE], reason ? reason
                                 : _("The result appears here once three photos are open"));
  update_mouth_overlay (self);
}

/* Busy from a request until its answer: the result on screen is not yet for the
 * document as it stands. */
static void
set_busy (CreaseWindow *self)
{
  gboolean busy = self->answered < self->submitted;

  if (busy == self->busy)
    return;
  self->busy = busy;
  g_object_notify_by_pspec (G_OBJECT (self), properties[PROP_BUSY]);
}

/* After each answer, a result or a refusal, for the request of @generation. */
static void
set_answered (CreaseWindow *self, guint64 generation)
{
  self->answered = MAX (self->answered, generation);
  g_object_notify_by_pspec (G_OBJECT (self), properties[PROP_RESULT_GENERATION]);
  set_busy (self);
}

#define ALL_METHODS (CREASE_METHOD_DAWF | CREASE_METHOD_ERI | CREASE_METHOD_VTC \
                     | CREASE_METHOD_MD | CREASE_METHOD_WARP)

static void
submit_run (CreaseWindow *self, CreaseMethods methods, CreaseRunFlags flags,
            CreaseTextures textures)
{
  const CreaseInputs *in = crease_document_get_inputs (self->doc);
  CreaseInputs run;

  /* A run still going answers a document that is no more: its result is not shown. */
  if (in->image[CREASE_ROLE_SN] == NULL || in->image[CREASE_ROLE_SE] == NULL
      || in->image[CREASE_ROLE_TN] == NULL)
    {
      /* What the checks said was about photos no longer open (an undo past them). */
      hide_state_message (self, CREASE_MESSAGE_CHECK);
      if (self->result != NULL || crease_result_view_get_stale (self->result_view) != NULL)
        _crease_window_mark_stale (self, _("not all three photos are open"));
      self->refused = self->submitted;
      return;
    }
  if (!_crease_window_check_inputs (self, in))
    {
      self->refused = self->submitted;
      return;
    }
  hide_state_message (self, CREASE_MESSAGE_CHECK);
  /* Aligned: the landmarks stay in the document but the run goes without them. The
   * worker copies what it is given. */
  run = *in;
  if (self->aligned)
    for (int r = 0; r < 3; r++)
      run.landmarks[r] = NULL;
  crease_worker_set_on_screen (self->worker, textures);
  crease_worker_set_ahead (self->worker, crease_result_view_needs_flipped (self->result_view));
  self->submitted = crease_worker_submit (self->worker, &run, methods, flags,
                                         preview_reduction (self), textures);
  self->previewed = (flags & CREASE_RUN_PREVIEW) != 0;
  self->last_run = self->submitted;
  self->rest_after = 0;
  set_busy (self);
}

/* @may_preview: a drag or stroke in progress may be previewed; a new photo never is (its
 * size is not known to the result view until an exact result). */
static void
schedule_run (CreaseWindow *self, gboolean may_preview)
{
  gboolean preview = may_preview && crease_document_in_group (self->doc);

  /* Textures only for what is on screen: another view's come when it is shown. A preview
   * computes only the methods on screen; the exact run every one. */
  if (preview)
    submit_run (self, crease_result_view_shown_methods (self->result_view), CREASE_RUN_PREVIEW,
                crease_result_view_needs_now (self->result_view));
  else
    submit_run (self, ALL_METHODS, CREASE_RUN_EXACT, crease_result_view_needs_now (self->result_view));
}

/* The end of a drag or stroke: first the exact result of what is on screen, then, as soon
 * as it is shown, the exact run of everything (the other methods and their CorD, the
 * hidden view's tiles), which finds every stage the two share kept. The first takes only
 * what a preview takes, and DaWF alone reads D_folds only on BM and next to it
 * (crease_folds_filter_box_kept()), so the result on screen comes sooner. */
static void
schedule_release (CreaseWindow *self)
{
  CreaseMethods shown = crease_result_view_shown_methods (self->result_view) | CREASE_METHOD_WARP;
  guint64 before;

  if ((shown & ALL_METHODS) == ALL_METHODS)
    {
      schedule_run (self, FALSE);
      return;
    }
  before = self->submitted;
  submit_run (self, shown, CREASE_RUN_EXACT, crease_result_view_needs_now (self->result_view));
  if (self->submitted != before)
    self->rest_after = self->submitted;
}

/* The textures of the view on screen, when the result shown lacks them (a view that was
 * not on screen when it came): made from it on the worker, a few milliseconds; or by a
 * run when it has not the method at all (a drag's preview computes only what it shows). */
void
_crease_window_show_views (CreaseWindow *self)
{
  CreaseTextures need = crease_result_view_needs_now (self->result_view);
  CreaseMethods methods = crease_result_view_shown_methods (self->result_view);

  crease_worker_set_on_screen (self->worker, need);
  /* Made while the worker is idle, so that the first Flip after a release is instant. */
  crease_worker_set_ahead (self->worker, crease_result_view_needs_flipped (self->result_view));
  if (self->result == NULL || crease_result_view_complete (self->result_view))
    return;
  if ((self->result->methods & methods) != methods)
    {
      schedule_run (self, TRUE);
      return;
    }
  if ((need & ~self->shown_asked) == 0)
    return;
  self->shown_asked |= need;
  self->submitted = crease_worker_show (self->worker, self->result, self->shown,
                                        self->shown_reduction, need);
  set_busy (self);
}

/* The photo whose landmarks the user changed last (-1: none since the photos came): the
 * core names the image where a fold shows, but every image shares the target's
 * triangles, so a target drag can fold the source neutral's mesh. The window names the
 * user's own action instead. */
static void
note_edited_role (CreaseWindow *self, guint what)
{
  for (int r = 0; r < 3; r++)
    {
      const CreaseLandmarks *now = crease_document_get_landmarks (self->doc, r);
      const CreaseLandmarks *seen = self->seen_landmarks[r];
      gboolean same = (now == NULL && seen == NULL)
                      || (now != NULL && seen != NULL && now->n == seen->n
                          && memcmp (now->points, seen->points, sizeof (CreasePoint) * now->n) == 0);

      if (same)
        continue;
      if ((what & CREASE_CHANGE_PHOTO) == 0)
        self->edited_role = r;
      g_clear_pointer (&self->seen_landmarks[r], crease_landmarks_free);
      self->seen_landmarks[r] = now ? crease_landmarks_copy (now) : NULL;
    }
  if (what & CREASE_CHANGE_PHOTO)
    self->edited_role = -1;
}

static void
on_reply (CreaseWorkerReply *reply, gpointer data)
{
  CreaseWindow *self = data;

  if (reply->textures_only)
    {
      if (reply->generation == self->shown)
        crease_result_view_take (self->result_view, reply);
      /* Textures made ahead answer no request. */
      if (!reply->ahead)
        set_answered (self, reply->answers);
      return;
    }
  if (reply->generation < self->shown)
    return;
  if (reply->generation <= self->refused)
    {
      set_answered (self, reply->answers);
      return;
    }
  if (reply->result == NULL)
    {
      /* The last good result stays on screen, marked out of date. */
      g_autofree char *text = _crease_window_failure_text (self, reply);

      _crease_window_set_folded (self, reply);
      _crease_window_show_state_message (self, text, TRUE, CREASE_MESSAGE_REFUSAL);
      _crease_window_mark_stale (self, _("the last change gave no result (see the message above)"));
      set_answered (self, reply->answers);
      return;
    }
  self->shown = reply->generation;
  self->shown_reduction = reply->reduction;
  self->shown_asked = 0;
  _crease_window_mark_stale (self, NULL);
  hide_state_message (self, CREASE_MESSAGE_REFUSAL);
  if (self->fold_shown)
    {
      _crease_window_set_folded (self, NULL);
      _crease_window_hide_message (self);
    }
  crease_result_view_take (self->result_view, reply);
  crease_result_view_take_mouth (self->result_view, g_steal_pointer (&reply->mouth));
  update_mouth_overlay (self);
  crease_worker_discard (self->worker, g_steal_pointer (&self->result),
                         (GDestroyNotify) crease_result_free);
  self->result = g_steal_pointer (&reply->result);
  /* The rest of a release is timed from the release, as the edit it answers. */
  show_figures (self, TRUE,
                (reply->finished_us - (reply->generation == self->rest_generation
                                       ? self->rest_since_us
                                       : reply->submitted_us)) / 1000.0,
                reply->generation == self->opened, reply->reduction);
  _crease_window_show_repairs (self, reply->reduction);
  /* Before it is answered, so that the window is not idle in between. */
  if (self->rest_after != 0 && reply->generation == self->rest_after
      && self->last_run == reply->generation)
    {
      schedule_run (self, FALSE);
      if (self->last_run != reply->generation)
        {
          self->rest_generation = self->submitted;
          self->rest_since_us = reply->submitted_us;
        }
    }
  /* The view may have changed while it was made. */
  _crease_window_show_views (self);
  /* Answered first: a handler sees "busy" as it now stands. */
  set_answered (self, reply->answers);
  g_signal_emit (self, signals[RESULT_SHOWN], 0, reply->generation, self->result);
}

/* --- Document --- */

static void
on_doc_changed (CreaseDocument *doc, guint what, CreaseWindow *self)
{
  if (what & (CREASE_CHANGE_PHOTO | CREASE_CHANGE_LANDMARKS))
    note_edited_role (self, what);
  if (what & CREASE_CHANGE_PHOTO)
    _crease_window_update_photo_views (self);
  else if (what & CREASE_CHANGE_NAMES)
    {
      _crease_window_show_roles (self);   /* an opened project's photo paths come after its photos */
      crease_side_panel_show_region_names (self->side_panel, self->result);
    }
  if (what & CREASE_CHANGE_PARAMS)
    apply_mouth (self);
  if (what != CREASE_CHANGE_NAMES)
    {
      _crease_window_animation_drop (self);
      schedule_run (self, !(what & CREASE_CHANGE_PHOTO));
      if (what & CREASE_CHANGE_PHOTO)
        self->opened = self->submitted;
    }
  /* Said after what the run says of the last change: a group (photos opened together)
   * is checked as it ends. */
  if ((what & (CREASE_CHANGE_PHOTO | CREASE_CHANGE_LANDMARKS)) && !crease_document_in_group (doc))
    _crease_window_check_sources (self);
}

static void
on_in_group (CreaseDocument *doc, GParamSpec *pspec, CreaseWindow *self)
{
  /* The drag or stroke ended: one exact run of the final state, if it was previewed (a
   * click that moved nothing, or a photo that ran exactly, needs none). */
  if (!crease_document_in_group (doc) && self->previewed)
    schedule_release (self);
  if (!crease_document_in_group (doc))
    _crease_window_check_sources (self);
}

void
crease_window_load_inputs (CreaseWindow *self, const CreaseInputs *inputs)
{
  _crease_window_mark_stale (self, NULL);
  _crease_window_animation_drop (self);
  self->refused = self->submitted;
  crease_result_view_clear (self->result_view);
  update_mouth_overlay (self);
  g_clear_pointer (&self->result, crease_result_free);
  show_figures (self, FALSE, 0, FALSE, 1);
  _crease_window_show_repairs (self, 1);
  crease_document_load (self->doc, inputs);
}

void
crease_window_load_demo (CreaseWindow *self)
{
  CreaseInputs inputs;
  g_autoptr (GError) error = NULL;

  crease_inputs_init (&inputs);
  /* CREASE_DEMO=drawn: the drawn faces, for the GUI tests that need a synthetic case. */
  if (g_strcmp0 (g_getenv ("CREASE_DEMO"), "drawn") == 0
      ? !crease_demo_generate (512, &inputs, &error) : !crease_demo_photos (&inputs, &error))
    {
      g_autofree char *text = g_strdup_printf (_("The built-in demo failed: %s"), error->message);

      crease_window_show_message (self, text, TRUE);
    }
  else
    {
      GSettings *settings = crease_window_get_settings (self);

      /* A new document takes d0 from the preferences. */
      if (settings)
        inputs.params.d0 = g_settings_get_double (settings, "default-d0");
      crease_window_load_inputs (self, &inputs);
    }
  crease_inputs_clear (&inputs);
}

/* --- Actions --- */

static void
action_open_demo (GtkWidget *widget, const char *name, GVariant *param)
{
  /* The demo replaces the document: unsaved changes are asked about first. */
  _crease_window_confirm_discard (CREASE_WINDOW (widget), crease_window_load_demo);
}

static void
apply_tool (CreaseWindow *self)
{
  gboolean brush = g_strcmp0 (self->tool, "brush") == 0;

  if (brush)
    crease_brush_tool_set_active (self->brush, TRUE);
  else
    {
      crease_brush_tool_set_active (self->brush, FALSE);
      crease_landmark_tool_activate (self->landmarks[CREASE_ROLE_SE]);
    }
  /* Painting shows the key frame of a sequence. */
  if (self->timeline)
    _crease_window_sequence_moved (self, crease_timeline_frame (self->timeline));
}

static void
apply_result_mode (CreaseWindow *self)
{
  _crease_window_animation_drop (self);
  crease_result_view_set_mode (self->result_view, crease_result_mode_from_string (self->result_mode));
  update_mouth_overlay (self);
  _crease_window_show_views (self);
}

/* --- GObject --- */

static void
crease_window_get_property (GObject *object, guint prop_id, GValue *value, GParamSpec *pspec)
{
  CreaseWindow *self = CREASE_WINDOW (object);

  switch (prop_id)
    {
    case PROP_TOOL:
      g_value_set_string (value, self->tool);
      break;
    case PROP_RESULT_MODE:
      g_value_set_string (value, self->result_mode);
      break;
    case PROP_BUSY:
      g_value_set_boolean (value, self->busy);
      break;
    case PROP_RESULT_GENERATION:
      g_value_set_uint64 (value, self->answered);
      break;
    case PROP_MESSAGE:
      g_value_set_string (value, crease_window_get_message (self));
      break;
    case PROP_PREVIEW_REDUCTION:
      g_value_set_int (value, self->preview_reduction);
      break;
    case PROP_SUGGESTED_REGIONS:
      g_value_set_int (value, _crease_window_get_suggested_regions (self));
      break;
    case PROP_DETECTING:
      g_value_set_boolean (value, _crease_window_get_detecting (self));
      break;
    case PROP_ALIGNED:
      g_value_set_boolean (value, self->aligned);
      break;
    case PROP_STALE:
      g_value_set_string (value, crease_result_view_get_stale (self->result_view));
      break;
    case PROP_MOUTH_OVERLAY:
      g_value_set_boolean (value, self->mouth_shown);
      break;
    case PROP_FIGURES_PENDING:
      g_value_set_boolean (value, self->figures_source != 0);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
    }
}

static void
crease_window_set_property (GObject *object, guint prop_id, const GValue *value,
                            GParamSpec *pspec)
{
  CreaseWindow *self = CREASE_WINDOW (object);

  switch (prop_id)
    {
    case PROP_TOOL:
      g_free (self->tool);
      self->tool = g_value_dup_string (value);
      if (self->brush)
        apply_tool (self);
      break;
    case PROP_RESULT_MODE:
      g_free (self->result_mode);
      self->result_mode = g_value_dup_string (value);
      if (self->result_view)
        apply_result_mode (self);
      break;
    case PROP_PREVIEW_REDUCTION:
      if (self->preview_reduction == g_value_get_int (value))
        return;
      self->preview_reduction = g_value_get_int (value);
      break;
    case PROP_ALIGNED:
      if (self->aligned == g_value_get_boolean (value))
        return;
      self->aligned = g_value_get_boolean (value);
      _crease_window_hide_message (self);
      if (self->timeline)
        _crease_window_animation_drop (self);
      if (self->doc)
        schedule_run (self, FALSE);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID (object, prop_id, pspec);
      return;
    }
  g_object_notify_by_pspec (object, pspec);
}

static void
crease_window_dispose (GObject *object)
{
  CreaseWindow *self = CREASE_WINDOW (object);

  /* The worker first: it joins its thread and drops an undelivered reply. Then the
   * widgets, which hold the tools, then the tools. */
  g_clear_pointer (&self->worker, crease_worker_free);
  g_clear_handle_id (&self->figures_source, g_source_remove);
  _crease_window_sequence_dispose (self);
  _crease_window_animation_dispose (self);
  _crease_window_detect_dispose (self);
  _crease_window_project_dispose (self);
  _crease_window_repair_dispose (self);
  if (self->doc)
    g_signal_handlers_disconnect_by_data (self->doc, self);
  gtk_widget_dispose_template (GTK_WIDGET (self), CREASE_TYPE_WINDOW);
  for (int r = 0; r < 3; r++)
    g_clear_pointer (&self->landmarks[r], crease_landmark_tool_free);
  g_clear_pointer (&self->brush, crease_brush_tool_free);
  g_clear_pointer (&self->result_view, crease_result_view_free);
  g_clear_pointer (&self->result, crease_result_free);
  for (int r = 0; r < 3; r++)
    g_clear_pointer (&self->seen_landmarks[r], crease_landmarks_free);
  g_clear_object (&self->doc);
  G_OBJECT_CLASS (crease_window_parent_class)->dispose (object);
}

static void
crease_window_finalize (GObject *object)
{
  CreaseWindow *self = CREASE_WINDOW (object);

  g_free (self->tool);
  g_free (self->result_mode);
  g_free (self->enlarged);
  g_free (self->last_folder);
  g_clear_pointer (&self->new_files, g_ptr_array_unref);
  G_OBJECT_CLASS (crease_window_parent_class)->finalize (object);
}

static void
crease_window_size_allocate (GtkWidget *widget, int width, int height, int baseline)
{
  GTK_WIDGET_CLASS (crease_window_parent_class)->size_allocate (widget, width, height, baseline);
  _crease_window_follow_bar (CREASE_WINDOW (widget));
}

static void
crease_window_class_init (CreaseWindowClass *klass)
{
  GObjectClass *object_class = G_OBJECT_CLASS (klass);
  GtkWidgetClass *widget_class = GTK_WIDGET_CLASS (klass);

  object_class->dispose = crease_window_dispose;
  object_class->finalize = crease_window_finalize;
  object_class->get_property = crease_window_get_property;
  object_class->set_property = crease_window_set_property;
  widget_class->size_allocate = crease_window_size_allocate;

  properties[PROP_TOOL] = g_param_spec_string ("tool", NULL, NULL, "landmarks",
                                               G_PARAM_READWRITE | G_PARAM_EXPLICIT_NOTIFY | G_PARAM_STATIC_STRINGS);
  properties[PROP_RESULT_MODE] = g_param_spec_string ("result-mode", NULL, NULL, "first",
                                                      G_PARAM_READWRITE | G_PARAM_EXPLICIT_NOTIFY | G_PARAM_STATIC_STRINGS);
  properties[PROP_BUSY] = g_param_spec_boolean ("busy", NULL, NULL, FALSE,
                                                 G_PARAM_READABLE | G_PARAM_EXPLICIT_NOTIFY | G_PARAM_STATIC_STRINGS);
  properties[PROP_RESULT_GENERATION] = g_param_spec_uint64 ("result-generation", NULL, NULL,
                                                            0, G_MAXUINT64, 0,
                                                            G_PARAM_READABLE | G_PARAM_EXPLICIT_NOTIFY | G_PARAM_STATIC_STRINGS);
  properties[PROP_MESSAGE] = g_param_spec_string ("message", NULL, NULL, "",
                                                  G_PARAM_READABLE | G_PARAM_EXPLICIT_NOTIFY | G_PARAM_STATIC_STRINGS);
  properties[PROP_PREVIEW_REDUCTION] = g_param_spec_int ("preview-reduction", NULL, NULL, 0, 8, 0,
                                                         G_PARAM_READWRITE | G_PARAM_EXPLICIT_NOTIFY | G_PARAM_STATIC_STRINGS);
  properties[PROP_SUGGESTED_REGIONS] = g_param_spec_int ("suggested-regions", NULL, NULL,
                                                         0, G_MAXINT, 0,
                                                         G_PARAM_READABLE | G_PARAM_EXPLICIT_NOTIFY | G_PARAM_STATIC_STRINGS);
  properties[PROP_DETECTING] = g_param_spec_boolean ("detecting", NULL, NULL, FALSE,
                                                     G_PARAM_READABLE | G_PARAM_EXPLICIT_NOTIFY | G_PARAM_STATIC_STRINGS);
  properties[PROP_ALIGNED] = g_param_spec_boolean ("aligned", NULL, NULL, FALSE,
                                                  G_PARAM_READWRITE | G_PARAM_EXPLICIT_NOTIFY | G_PARAM_STATIC_STRINGS);
  properties[PROP_STALE] = g_param_spec_string ("stale", NULL, NULL, NULL,
                                                G_PARAM_READABLE | G_PARAM_EXPLICIT_NOTIFY | G_PARAM_STATIC_STRINGS);
  properties[PROP_MOUTH_OVERLAY] = g_param_spec_boolean ("mouth-overlay", NULL, NULL, FALSE,
                                                         G_PARAM_READABLE | G_PARAM_EXPLICIT_NOTIFY | G_PARAM_STATIC_STRINGS);
  properties[PROP_FIGURES_PENDING] = g_param_spec_boolean ("figures-pending", NULL, NULL, FALSE,
                                                          G_PARAM_READABLE | G_PARAM_EXPLICIT_NOTIFY | G_PARAM_STATIC_STRINGS);
  g_object_class_install_properties (object_class, N_PROPS, properties);
  signals[RESULT_SHOWN] = g_signal_new ("result-shown", G_TYPE_FROM_CLASS (klass), G_SIGNAL_RUN_LAST,
                                        0, NULL, NULL, NULL, G_TYPE_NONE, 2, G_TYPE_UINT64,
                                        G_TYPE_POINTER);
  signals[LANDMARKS_DETECTED] = g_signal_new ("landmarks-detected", G_TYPE_FROM_CLASS (klass),
                                              G_SIGNAL_RUN_LAST, 0, NULL, NULL, NULL,
                                              G_TYPE_NONE, 1, G_TYPE_STRING);

  g_type_ensure (CREASE_TYPE_CANVAS);
  g_type_ensure (CREASE_TYPE_MESSAGE_BAR);
  g_type_ensure (CREASE_TYPE_SIDE_PANEL);
  gtk_widget_class_set_template_from_resource (widget_class, "/org/crease/Crease/crease-window.ui");
  gtk_widget_class_bind_template_child (widget_class, CreaseWindow, message_bar);
  gtk_widget_class_bind_template_child (widget_class, CreaseWindow, view_grid);
  gtk_widget_class_bind_template_child (widget_class, CreaseWindow, side_panel);
  gtk_widget_class_bind_template_child_full (widget_class, "sn_frame", FALSE, G_STRUCT_OFFSET (CreaseWindow, frame[0]));
  gtk_widget_class_bind_template_child_full (widget_class, "se_frame", FALSE, G_STRUCT_OFFSET (CreaseWindow, frame[1]));
  gtk_widget_class_bind_template_child_full (widget_class, "tn_frame", FALSE, G_STRUCT_OFFSET (CreaseWindow, frame[2]));
  gtk_widget_class_bind_template_child_full (widget_class, "te_frame", FALSE, G_STRUCT_OFFSET (CreaseWindow, frame[3]));
  gtk_widget_class_bind_template_child_full (widget_class, "sn_canvas", FALSE, G_STRUCT_OFFSET (CreaseWindow, canvas[0]));
  gtk_widget_class_bind_template_child_full (widget_class, "se_canvas", FALSE, G_STRUCT_OFFSET (CreaseWindow, canvas[1]));
  gtk_widget_class_bind_template_child_full (widget_class, "tn_canvas", FALSE, G_STRUCT_OFFSET (CreaseWindow, canvas[2]));
  gtk_widget_class_bind_template_child_full (widget_class, "te_canvas", FALSE, G_STRUCT_OFFSET (CreaseWindow, canvas[3]));

  gtk_widget_class_install_action (widget_class, "win.open-photo", "i", _crease_window_action_open_photo);
  gtk_widget_class_install_action (widget_class, "win.open-demo", NULL, action_open_demo);
  gtk_widget_class_install_action (widget_class, "win.new-project", NULL, _crease_window_action_new_project);
  _crease_window_views_class_init (widget_class);
  gtk_widget_class_install_property_action (widget_class, "win.tool", "tool");
  gtk_widget_class_install_property_action (widget_class, "win.result-mode", "result-mode");
  gtk_widget_class_install_property_action (widget_class, "win.aligned", "aligned");

  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_z, GDK_CONTROL_MASK, "win.undo", NULL);
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_z, GDK_CONTROL_MASK | GDK_SHIFT_MASK, "win.redo", NULL);
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_Z, GDK_CONTROL_MASK | GDK_SHIFT_MASK, "win.redo", NULL);
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_x, 0, "win.flip", NULL);
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_P, GDK_SHIFT_MASK, "win.brush-mode", "s", "paint");
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_E, GDK_SHIFT_MASK, "win.brush-mode", "s", "erase");
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_F, GDK_SHIFT_MASK, "win.brush-mode", "s", "fill");
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_1, GDK_ALT_MASK, "win.result-mode", "s", "first");
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_2, GDK_ALT_MASK, "win.result-mode", "s", "second");
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_3, GDK_ALT_MASK, "win.result-mode", "s", "warp");
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_4, GDK_ALT_MASK, "win.result-mode", "s", "split");
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_5, GDK_ALT_MASK, "win.result-mode", "s", "difference");
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_n, GDK_CONTROL_MASK, "win.new-project", NULL);
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_b, 0, "win.tool", "s", "brush");
  gtk_widget_class_add_binding_action (widget_class, GDK_KEY_l, 0, "win.tool", "s", "landmarks");
  _crease_window_detect_class_init (widget_class);
  _crease_window_project_class_init (widget_class);
  _crease_window_repair_class_init (widget_class);
  _crease_window_regions_class_init (widget_class);
  _crease_window_animation_class_init (widget_class);
  _crease_window_sequence_class_init (widget_class);
  gtk_widget_class_bind_template_child (widget_class, CreaseWindow, recent_menu);
  gtk_widget_class_bind_template_child (widget_class, CreaseWindow, start_page);
  gtk_widget_class_bind_template_child (widget_class, CreaseWindow, start_new);
  gtk_widget_class_bind_template_child (widget_class, CreaseWindow, start_recent);
  gtk_widget_class_bind_template_child (widget_class, CreaseWindow, swap_sources);
  gtk_widget_class_bind_template_child_full (widget_class, "sn_title", FALSE, G_STRUCT_OFFSET (CreaseWindow, title[0]));
  gtk_widget_class_bind_template_child_full (widget_class, "se_title", FALSE, G_STRUCT_OFFSET (CreaseWindow, title[1]));
  gtk_widget_class_bind_template_child_full (widget_class, "tn_title", FALSE, G_STRUCT_OFFSET (CreaseWindow, title[2]));
}

static void
update_history_actions (CreaseWindow *self)
{
  gtk_widget_action_set_enabled (GTK_WIDGET (self), "win.undo", crease_document_can_undo (self->doc));
  gtk_widget_action_set_enabled (GTK_WIDGET (self), "win.redo", crease_document_can_redo (self->doc));
}

static void
notify_message (CreaseWindow *self)
{
  /* The bar's own dismiss button hides it too. */
  if (!crease_message_bar_get_revealed (self->message_bar))
    self->message_kind = CREASE_MESSAGE_OTHER;
  g_object_notify_by_pspec (G_OBJECT (self), properties[PROP_MESSAGE]);
}

static void
on_radius_changed (double radius, gpointer data)
{
  crease_side_panel_set_radius (CREASE_SIDE_PANEL (data), radius);
}

static void
crease_window_init (CreaseWindow *self)
{
  self->tool = g_strdup ("landmarks");
  self->result_mode = g_strdup ("first");
  self->enlarged = g_strdup ("");
  self->edited_role = -1;
  gtk_widget_init_template (GTK_WIDGET (self));

  self->doc = crease_document_new ();
  self->worker = crease_worker_new (on_reply, self);
  _crease_window_setup_views (self);
  _crease_window_views_init (self);
  _crease_window_detect_init (self);
  _crease_window_project_init (self);
  _crease_window_repair_init (self);
  _crease_window_animation_init (self);
  _crease_window_sequence_init (self);
  crease_brush_tool_set_radius_notify (self->brush, on_radius_changed, self->side_panel);
  crease_side_panel_setup (self->side_panel, self->doc, self->brush);
  g_signal_connect (self->doc, "changed", G_CALLBACK (on_doc_changed), self);
  g_signal_connect (self->doc, "notify::in-group", G_CALLBACK (on_in_group), self);
  g_signal_connect_swapped (self->side_panel, "notify::overlay-visible", G_CALLBACK (_crease_window_apply_overlay), self);
  g_signal_connect_swapped (self->side_panel, "notify::overlay-opacity", G_CALLBACK (_crease_window_apply_overlay), self);
  g_signal_connect_swapped (self->side_panel, "notify::overlay-on-result", G_CALLBACK (_crease_window_apply_overlay), self);
  g_signal_connect_swapped (self->side_panel, "notify::mirror", G_CALLBACK (_crease_window_apply_mirror), self);
  g_signal_connect_swapped (self->side_panel, "notify::compare", G_CALLBACK (_crease_window_apply_compare), self);
  g_signal_connect_swapped (self->side_panel, "notify::mouth-on-result", G_CALLBACK (apply_mouth),
                            self);
  g_signal_connect_swapped (self->doc, "notify::can-undo", G_CALLBACK (update_history_actions), self);
  g_signal_connect_swapped (self->message_bar, "notify::text", G_CALLBACK (notify_message), self);
  g_signal_connect_swapped (self->message_bar, "notify::revealed", G_CALLBACK (notify_message),
                            self);
  update_history_actions (self);
  _crease_window_relayout (self);
  apply_tool (self);
  _crease_window_apply_overlay (self);
  _crease_window_update_photo_views (self);
}

CreaseWindow *
crease_window_new (GtkApplication *app)
{
  return g_object_new (CREASE_TYPE_WINDOW, "application", app, NULL);
}

CreaseDocument *
crease_window_get_document (CreaseWindow *self)
{
  return self->doc;
}

CreaseLandmarkTool *
crease_window_get_landmark_tool (CreaseWindow *self, CreaseRole role)
{
  g_return_val_if_fail (role < 3, NULL);
  return self->landmarks[role];
}

void
_crease_window_detect_changed (CreaseWindow *self)
{
  g_object_notify_by_pspec (G_OBJECT (self), properties[PROP_SUGGESTED_REGIONS]);
  g_object_notify_by_pspec (G_OBJECT (self), properties[PROP_DETECTING]);
}

void
_crease_window_emit_landmarks_detected (CreaseWindow *self, const char *summary)
{
  g_signal_emit (self, signals[LANDMARKS_DETECTED], 0, summary);
}
