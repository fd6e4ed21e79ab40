/* SPDX-License-Identifier: GPL-3.0-or-later */
/* What test-live.c, test-live-kept.c and test-live-idle.c share: runs against a cold one, and the inputs. */
#pragma once

#include "crease-pipeline.h"
#include "crease-pipeline-private.h"

/* The exact run of @in on @live against a fresh pipeline's (the warp, D_folds and F_sn to
 * the bit, the methods within half a grey level). */
void compare_with_cold (CreasePipeline *live, const CreaseInputs *in);
/* Whether @result's timings name @stage, that is it ran. */
gboolean ran_stage (const CreaseResult *result, const char *stage);
/* A DaWF and ERI preview of @in: whether it filtered D_folds. */
gboolean preview_ran_folds (CreasePipeline *live, const CreaseInputs *in);
/* A preview of @in, then its exact result against a cold run's. */
void run_live (CreasePipeline *live, const CreaseInputs *in, gboolean folds_expected);
/* A painted pixel with only its own region's pixels within 4 px. */
gboolean interior_pixel (const CreaseLabels *labels, int *px, int *py);
/* The drawn demo at 256 px mapping its folds, its region map logged for dabs; @painted
 * gets the painted bounds. */
void folds_inputs (CreaseInputs *in, CreaseLabelsLog *log, CreaseRect *painted);
/* A DaWF and ERI run of @in with @flags, which must not fail. */
CreaseResult *run_flags (CreasePipeline *live, const CreaseInputs *in, CreaseRunFlags flags);

/* Adds test-live-kept.c's tests: what a live pipeline keeps between edits. */
void live_add_kept_tests (void);
/* Adds test-live-idle.c's tests: the factorisation made while idle. */
void live_add_idle_tests (void);
