/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The live benchmark's state, shared by its driver (crease-bench-responsiveness.c) and its
 * report (crease-bench-responsiveness-report.c). */
#pragma once

#include "crease-window.h"

#define N_EDITS 40
#define MOVED_LANDMARK 48   /* the right mouth corner of the source expression */
#define DAB_RADIUS 15.0     /* a 30 px brush */
#define DAB_STEP 3.0        /* px between dabs: 40 dabs over 120 px */
#define STALL_MS 16.0
#define FRAME_W 4000
#define FRAME_H 3000

typedef enum {
  ACT_DRAG, ACT_PAINT, ACT_ERASE, ACT_D0, ACT_FLIP, ACT_AUTOSAVE, ACT_SAVE, ACT_EXPORT_RESULT,
  ACT_EXPORT_SHEET, ACT_EXPORT_PNG, N_ACTIONS
} Action;
#define N_LIVE ACT_FLIP       /* the actions timed edit by edit */

/* Flip: rounds of a landmark moved and released, then Flip pressed once the result of
 * every method is on screen (and the editor idle) and FLIP_DELAY_MS later, as a hand
 * would, then FLIPS_AFTER more flips of the same result. FLIPS_AFTER is odd, so that
 * every round ends on the view it started from: with an even count the 4000×3000 actions
 * after the 1350×1350 flip ran with ERI on screen, and timed ERI's run, not DaWF's. */
#define FLIP_ROUNDS 5
#define FLIPS_AFTER 5
#define FLIP_DELAY_MS 150
#define FLIP_AGAIN_MS 50

typedef enum {
  WAIT_FIRST, WAIT_PAUSE, WAIT_EDIT, WAIT_PAINT, WAIT_FINAL, WAIT_FILE, WAIT_FLIP_RESULT, WAIT_FLIP_PRESS,
  WAIT_FLIP_ANSWER, WAIT_FLIP_PAINT, DONE
} Phase;

typedef struct {
  GArray *worker_ms;        /* double ms: the pipeline and textures, per result */
  GArray *screen_ms;        /* double ms: edit to its result painted */
  double handover_max;      /* an upper bound: the whole loop iteration that took a reply */
  double handover_cpu_max;  /* ... the main thread's CPU time in it */
  double figures_max;       /* the iteration that put a result's figures in the side panel */
  double figures_cpu_max;
  double submit_max;        /* the edit call itself on the main thread */
  double release_ms;        /* end of the edit to the exact result on screen */
  double complete_ms;       /* ... to every method's exact result shown, the window idle */
  double longest_iteration; /* main loop, any cause */
  guint stalls;
  double longest_unpainted; /* of the iterations that painted no frame */
  guint stalls_unpainted;
  double written_ms;        /* autosave, save, export: start to the file on disk; < 0 never */
  double resident_mb, peak_mb;   /* the editor's memory at the start, and its peak */
  GArray *first_flip_ms;    /* double ms: a round's first Flip, key to the flipped view painted */
  GArray *later_flip_ms;    /* ... the flips after it, of the same result */
  gboolean skipped;         /* not in CREASE_BENCH_ACTIONS */
} Figures;

typedef struct {
  CreaseWindow *window;
  Phase phase;
  Action action;
  int frame;                /* 0: the pair's own size, 1: padded */
  int edit;
  gint64 t0;
  gboolean measuring;
  gboolean final_shown;
  gboolean exact_shown;     /* a result of the release shown, not yet painted */
  gboolean exact_painted;
  int reduction;
  CreasePoint origin;       /* the dragged landmark's start */
  CreasePoint dab_start, dab_dir;
  guint8 region;            /* painted by the stroke */
  double d0;
  int width, height;        /* of the target on screen */
  Figures fig[2][N_ACTIONS];
  char *frame_dir;
  guint watchdog;
  double call_ms;           /* the last edit call's, for the verbose lines */
  gint64 frame_start;       /* the frame clock's before-paint */
  char *save_dir;           /* where the save action writes */
  char *written;            /* the file autosave or save is awaited at */
  gint64 written_at;        /* when it was seen, µs; 0 not yet */
  guint renames;
  int flips;                /* in this round of the flip action */
} Bench;

extern const char *const action_names[N_ACTIONS];
extern const char *const export_names[N_ACTIONS];
extern Bench bench;

/* The driver's (crease-bench-responsiveness.c): the figures of the action and frame under
 * way, and the next action started (or the next frame, or the end). */
Figures *bench_figures (void);
void bench_next_action (void);

/* crease-bench-responsiveness-write.c: autosave's interval, VmRSS or VmHWM in MB, the
 * peak reset, and the write action under way started. */
void bench_set_autosave_interval (int seconds);
double bench_memory_mb (const char *field);
void bench_reset_peak (void);
void bench_begin_write (void);

/* Prints every action's figures and the cold synth's, as the usage comment says. */
void bench_print_figures (void);
