/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The window's instance struct and the functions its files share (a leading underscore:
 * private to the window, as in GNOME Text Editor). */
#pragma once

#include "crease-brush-tool.h"
#include "crease-message-bar.h"
#include "crease-project.h"
#include "crease-result-view.h"
#include "crease-timeline.h"
#include "crease-window.h"
#include "crease-window-detect.h"
#include "crease-window-project.h"
#include "crease-window-repair.h"

G_BEGIN_DECLS

typedef struct _CreaseWindowSequence CreaseWindowSequence;

typedef enum {
  CREASE_MESSAGE_OTHER,           /* said once, dismissed by the user or the next message */
  CREASE_MESSAGE_CHECK,           /* why no run starts: goes when a run starts */
  CREASE_MESSAGE_REFUSAL,         /* why a run gave no result: goes with the next result */
} CreaseMessageKind;

struct _CreaseWindow {
  GtkApplicationWindow parent_instance;

  CreaseMessageBar *message_bar;
  GtkGrid *view_grid;
  GtkWidget *frame[CREASE_N_ROLES];
  CreaseCanvas *canvas[CREASE_N_ROLES];
  CreaseSidePanel *side_panel;

  CreaseDocument *doc;
  CreaseWorker *worker;
  CreaseLandmarkTool *landmarks[3];
  CreaseBrushTool *brush;
  CreaseResultView *result_view;
  CreaseResult *result;           /* the last good result */

  char *tool;                     /* "landmarks" or "brush" */
  char *result_mode;
  char *enlarged;                 /* "", "sn", "se", "tn", "te" */
  int active_view;                /* the view the keys went to last (Ctrl+Tab moves on) */
  GtkWidget *title[3];            /* the photo views' titles: role and file */
  GtkWidget *swap_sources;        /* trades the source photos' roles */
  int follow_height;              /* where the message bar ended when the titles were placed */
  guint64 submitted;              /* the generation of the last request */
  guint64 opened;                 /* the request made as photos came: no edit to time */
  guint64 answered;               /* ... of the last answer, a result or a refusal */
  guint64 shown;                  /* ... of the result on screen */
  int shown_reduction;            /* ... the reduction it was made at */
  CreaseTextures shown_asked;     /* textures asked for it since (crease_worker_show()) */
  gboolean busy;                  /* answered < submitted */
  int preview_reduction;          /* 0: chosen from the result view's zoom */
  gboolean fold_shown;
  gboolean mouth_shown;           /* the filled mouth is drawn on the result ("mouth-overlay") */
  gboolean previewed;             /* the last request was a preview */
  guint64 rest_after;             /* a release's run of what is shown: the rest follows it */
  guint64 rest_generation;        /* ... the run of the rest, timed from @rest_since_us */
  gint64 rest_since_us;
  guint figures_source;           /* a result's figures, shown after its picture (show_figures) */
  double figures_ms;              /* ... what they say of it */
  gboolean figures_opened;
  int figures_reduction;
  guint64 last_run;               /* the last run request (not crease_worker_show()'s) */
  guint64 refused;                /* the last request when a check refused a run: older answers are not shown */
  gsize painted_hint;             /* a painted pixel of the map, as found last */
  gboolean aligned;               /* photos on one grid: runs without landmarks (doc/algorithm.md §8) */
  gconstpointer sources_checked[2];   /* the source photos whose roles were checked */
  int edited_role;                /* the photo whose landmarks changed last, or -1 */
  CreaseLandmarks *seen_landmarks[3];   /* as they were: what changed is found by comparing */
  CreaseWindowDetect *detect;     /* automatic landmarks, suggested regions */
  CreaseWindowProject *project;   /* the document's file, autosave, export */
  char *exporting;                /* the file an export is writing on a thread, or NULL */
  CreaseMessageKind message_kind; /* what the message shown is about */
  char *repairs_said;             /* the repairs' message last shown (crease-window-repair.c) */
  gboolean repairs_exact;         /* the result on screen is an exact one */
  GMenu *recent_menu;
  GtkWidget *start_page;          /* shown while no photo is open */
  GtkWidget *start_new;
  GtkWidget *start_recent;         /* the start page's recent projects */
  GPtrArray *new_files;           /* photos read for a new project, until it replaces this one */
  char *last_folder;              /* where the last chooser went: the next starts there */
  GtkWidget *timeline_box;        /* under the source expression */
  GtkWidget *timeline_row;        /* it and a sequence's bar: under the source expression, */
  GtkWidget *se_column;           /* its canvas's box, or under the strip (relayout) */
  CreaseTimeline *timeline;
  CreaseWindowSequence *sequence; /* a source sequence (crease-window-sequence.c) */
};

void _crease_window_hide_message (CreaseWindow *window);
void _crease_window_show_state_message (CreaseWindow *window, const char *text, gboolean error,
                                        CreaseMessageKind kind);
void _crease_window_mark_stale (CreaseWindow *window, const char *reason);
/* Has the textures of the view on screen made when the result shown lacks them. */
void _crease_window_show_views (CreaseWindow *window);
gboolean _crease_window_check_inputs (CreaseWindow *window, const CreaseInputs *in);

/* In crease-window-outside.c: called with what was asked once the user chose to read the
 * photos (owning @project and @problems). */
typedef void (*CreaseOutsideAnswered) (CreaseWindow *window, const char *path,
                                       CreaseProject *project, GPtrArray *problems,
                                       gboolean remember);
/* Asks whether to read the photos of @project (loaded from @path, taken over with
 * @problems) that lie outside its folder, naming each and the folder: "Open Anyway"
 * calls @go; Cancel leaves the document as it is, with a message. */
void _crease_window_ask_outside (CreaseWindow *window, const char *path,
                                 CreaseProject *project, GPtrArray *problems,
                                 gboolean remember, CreaseOutsideAnswered go);
/* A proposal or a detection started or ended: notifies "suggested-regions", "detecting". */
void _crease_window_detect_changed (CreaseWindow *window);
/* Emits "landmarks-detected" with what the message bar says of it. */
void _crease_window_emit_landmarks_detected (CreaseWindow *window, const char *summary);
/* win.open-photo (i: the role): a file chooser for one photo. */
void _crease_window_action_open_photo (GtkWidget *widget, const char *name, GVariant *param);
/* The views' names, in role order: "sn", "se", "tn", "te". */
extern const char *const _crease_window_view_names[CREASE_N_ROLES];
/* Undo, redo, flip, brush modes, dismiss, fit and enlarge (crease-window-views.c). */
void _crease_window_views_class_init (GtkWidgetClass *widget_class);
/* The top views' titles go below the message bar: called after each layout. */
void _crease_window_follow_bar (CreaseWindow *window);
/* Follows which view the keys go to (after setup_views). */
void _crease_window_views_init (CreaseWindow *window);
/* Lays the four views out: a 2 × 2 grid, or the enlarged one over a strip of the others. */
void _crease_window_relayout (CreaseWindow *window);
/* The four views' canvases, tools and drop targets (in init). */
void _crease_window_setup_views (CreaseWindow *window);
/* The photo views follow the document's photos; their titles its file names. */
void _crease_window_update_photo_views (CreaseWindow *window);
void _crease_window_show_roles (CreaseWindow *window);
/* The side panel's overlay, mirror and compare settings, applied to the views. */
void _crease_window_apply_overlay (CreaseWindow *window);
void _crease_window_apply_mirror (CreaseWindow *window);
void _crease_window_apply_compare (CreaseWindow *window);
/* Region map import and export (win.import-regions, win.export-regions). */
void _crease_window_regions_class_init (GtkWidgetClass *widget_class);
/* Every chooser starts in the folder of the last file chosen. */
void _crease_window_chooser_start (CreaseWindow *window, GtkFileChooserNative *chooser);
void _crease_window_remember_folder (CreaseWindow *window, GFile *file);
/* win.new-project: one chooser per photo, in role order; they replace the document once
 * its unsaved changes are asked about. */
void _crease_window_action_new_project (GtkWidget *widget, const char *name, GVariant *param);
/* Photos dropped on an input view fill it and the views after it; a project opens as
 * crease_window_open_given() opens it. */
gboolean _crease_window_on_drop (GtkDropTarget *target, const GValue *value, double x, double y,
                                 CreaseWindow *window);
/* Files dropped on the start page: a project, or photos in the roles' order. */
gboolean _crease_window_on_start_drop (GtkDropTarget *target, const GValue *value, double x,
                                       double y, CreaseWindow *window);

/* The timeline and Export Animation (crease-window-animation.c). */
void _crease_window_animation_class_init (GtkWidgetClass *widget_class);
void _crease_window_animation_init (CreaseWindow *window);
void _crease_window_animation_dispose (CreaseWindow *window);
/* What changes the animation: its frames are dropped. */
void _crease_window_animation_drop (CreaseWindow *window);
/* The document's inputs to animate (@out filled, to be cleared) and the method shown, or
 * FALSE with the reason said in the message bar. */
gboolean _crease_window_animation_inputs (CreaseWindow *window, CreaseInputs *out,
                                          CreaseMethods *method);

/* A source sequence as the source expression (crease-window-sequence.c): win.open-sequence,
 * the bar under the timeline with the neutral and key frames. */
void _crease_window_sequence_class_init (GtkWidgetClass *widget_class);
void _crease_window_sequence_init (CreaseWindow *window);
void _crease_window_sequence_dispose (CreaseWindow *window);
/* Whether the document's source pair are frames of the sequence opened. */
gboolean _crease_window_sequence_active (CreaseWindow *window);
/* The document changed: the timeline and the bar follow whether it is on a sequence. */
void _crease_window_sequence_update (CreaseWindow *window);
/* The playhead is at @frame (-1: none): the source view shows that frame, except the key
 * frame while the brush is the tool. */
void _crease_window_sequence_moved (CreaseWindow *window, int frame);
/* On a sequence: fills @run's sequence part and returns TRUE. */
gboolean _crease_window_sequence_fill_run (CreaseWindow *window, CreaseTimelineRun *run);
/* The sequence into @project (its path, neutral and key frames), with no path for the
 * source photos, which are its frames. */
void _crease_window_sequence_fill_project (CreaseWindow *window, CreaseProject *project);
/* For a project with a sequence: reads it on a thread, then goes on with
 * _crease_window_open_read_with() (@project and @problems taken over); FALSE when it
 * cannot (a problem added to @problems), and the caller goes on without it. */
gboolean _crease_window_sequence_open_project (CreaseWindow *window, const char *path,
                                               CreaseProject *project, GPtrArray *problems,
                                               gboolean remember);
/* In crease-window-project.c: the rest of opening @project from @path (both taken over),
 * its source pair from @sources (nullable: from its photos). */
void _crease_window_open_read_with (CreaseWindow *window, const char *path,
                                    CreaseProject *project, GPtrArray *problems,
                                    gboolean remember, const CreaseInputs *sources);
/* In crease-window-open.c: a saved demo's photos (it names none) into @inputs. */
gboolean _crease_window_fill_demo (const CreaseProject *project, CreaseInputs *inputs,
                                   GPtrArray *problems, const char *path);

G_END_DECLS
