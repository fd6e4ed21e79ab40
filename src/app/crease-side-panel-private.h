/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The side panel's instance struct and the functions its files share (a leading
 * underscore: private to the panel). */
#pragma once

#include "crease-side-panel.h"

G_BEGIN_DECLS

#define N_REGIONS CREASE_DOCUMENT_MAX_REGIONS

struct _CreaseSidePanel {
  GtkWidget parent_instance;

  GtkLabel *cord_mapped_title;
  /* By crease_mapping_index: CorD, CorD0, CorD against the folds mapped. */
  GtkLabel *cord[CREASE_N_MAPPINGS], *cord0[CREASE_N_MAPPINGS], *cord_mapped[CREASE_N_MAPPINGS];
  GtkDropDown *compare_first, *compare_second, *geometry;
  GtkToggleButton *mode_first, *mode_second;
  GtkLabel *region_cords;
  GtkLabel *range_warning;
  GtkLabel *updated;
  GtkSpinButton *d0, *sigma, *epsilon;
  GtkScale *intensity;
  GtkCheckButton *mouth_check, *align_check, *colour_check, *detail_check;
  GtkCheckButton *mouth_on_result;
  GtkGrid *regions;
  GtkToggleButton *mode_paint, *mode_erase, *mode_fill;
  GtkSpinButton *radius;
  GtkCheckButton *show_overlay;
  GtkCheckButton *overlay_on_result;
  GtkScale *opacity;
  GtkCheckButton *mirror;

  GtkCheckButton *region_pick[N_REGIONS + 1];
  GtkEntry *region_name[N_REGIONS + 1];
  GtkCheckButton *lambda_set[N_REGIONS + 1];
  GtkSpinButton *lambda[N_REGIONS + 1];
  double lowered[N_REGIONS + 1];   /* the dip's share in % (0: none), marked after λ */

  CreaseDocument *doc;
  CreaseBrushTool *brush;
  gulong changed_id;
  gboolean syncing;       /* widgets being set from the document: no edits back */
  double auto_lambda[N_REGIONS + 1];
};

/* The compare drop-downs' items, in their order. */
#define CREASE_SIDE_PANEL_N_COMPARE 4
extern const CreaseMethods _crease_side_panel_compare_methods[CREASE_SIDE_PANEL_N_COMPARE];

char *_crease_side_panel_shown_region_name (CreaseSidePanel *self, int r);
void _crease_side_panel_mark_lowered (CreaseSidePanel *self, int r, double share);

G_END_DECLS
