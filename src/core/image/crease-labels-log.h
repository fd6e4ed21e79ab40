/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The recent history of a region map: which rectangle each change touched, so that a
 * copy of the map can be brought up to date by copying only those pixels. */
#pragma once

#include "crease-labels.h"

G_BEGIN_DECLS

typedef struct _CreaseLabelsLog CreaseLabelsLog;

CreaseLabelsLog *crease_labels_log_new (void);
void crease_labels_log_free (CreaseLabelsLog *log);

/* Records that the map became the one of @stamp (non-zero, never given before) by a
 * change inside @box, or anywhere when @box is NULL. */
void crease_labels_log_add (CreaseLabelsLog *log, guint64 stamp, const CreaseRect *box);

/* TRUE when the map of @to differs from the map of @from only inside @box (width 0 when
 * they are the same), both stamps being in the log's history with no whole-map change
 * between them; FALSE when the log cannot tell. */
gboolean crease_labels_log_since (const CreaseLabelsLog *log, guint64 from, guint64 to,
                                  CreaseRect *box);

/* Copies @src's pixels inside @box into @dest (both of one size). */
void crease_labels_copy_rect (CreaseLabels *dest, const CreaseLabels *src,
                              const CreaseRect *box);
/* Writes the w × h labels of @patch (a crease_labels_crop() of @box) into @dest. */
void crease_labels_put (CreaseLabels *dest, const CreaseLabels *patch, const CreaseRect *box);
/* Whether @a and @b agree inside @box. */
gboolean crease_labels_equal_in (const CreaseLabels *a, const CreaseLabels *b,
                                 const CreaseRect *box);

/* The painted pixels' bounds of @now, a map that differs from @before only inside @box,
 * from @before's bounds @bounds (width 0 when nothing was painted), without a scan of the
 * whole map. FALSE when the pixels inside @box cannot tell (an erase took the last pixels
 * of an edge of @bounds): scan @now then. @out may be @bounds; width 0 when none. */
gboolean crease_labels_bounds_after (const CreaseLabels *before, const CreaseLabels *now,
                                     const CreaseRect *box, const CreaseRect *bounds,
                                     CreaseRect *out);
/* The same, from @was, the labels of @box before (a crease_labels_crop() of it): @now is
 * the map itself, written in place. */
gboolean crease_labels_bounds_after_crop (const CreaseLabels *was, const CreaseLabels *now,
                                          const CreaseRect *box, const CreaseRect *bounds,
                                          CreaseRect *out);
/* Whether @now inside @box holds @was (a crease_labels_crop() of @box). */
gboolean crease_labels_equal_crop (const CreaseLabels *was, const CreaseLabels *now,
                                   const CreaseRect *box);

G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseLabelsLog, crease_labels_log_free)

G_END_DECLS
