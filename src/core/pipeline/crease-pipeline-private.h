/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The pipeline's state, shared by its stages (crease-pipeline.c) and its outputs
 * (crease-pipeline-outputs.c). Private to the core. */
#pragma once

#include "crease-dawf.h"
#include "crease-folds.h"
#include "crease-mesh.h"
#include "crease-mouth.h"
#include "crease-pipeline.h"
#include "crease-warp.h"

G_BEGIN_DECLS

/* A stage remembers the stamps of what it read and the stamp of what it produced; a
 * stamp is a number from one counter, so "changed" is "has a new stamp". */
#define MAX_KEYS 8

typedef struct {
  guint64 keys[MAX_KEYS];
  guint64 out;
} Stage;

/* A method's RGB and D_syn: the warp's outside @bm, and at each pixel of @bm (guint32,
 * ascending) the conversion of the Y in @ys (float, one per pixel), on the warp of
 * @warp_stamp and the colour mode @colour. */
typedef struct {
  CreaseImage *rgb, *d_syn;
  GArray *bm, *ys;
  guint64 warp_stamp;
  int colour;
} CreaseOutBuffer;

/* A D_folds plane kept with what it read, whether a preview made it, when last used. */
typedef struct {
  CreaseImage *plane;
  Stage stage;
  gboolean previewed;
  guint64 read_on;                  /* as folds_read_on */
  guint64 used;
} CreaseFoldsKept;

/* The caller's map as it was at the last run, while the pipeline shares it
 * (crease_pipeline_share_labels()): each tile copied before its first write since. */
typedef struct {
  int tiles_x, tiles_y;
  guint8 **tiles;                   /* CREASE_LABELS_BEFORE_TILE² labels, NULL: unwritten */
  CreaseRect box;                   /* the tiles saved */
} CreaseLabelsBefore;

#define CREASE_LABELS_BEFORE_TILE 64

struct _CreasePipeline {
  guint64 clock;

  /* Inputs of the last run, to tell what changed. */
  CreaseImage *image[3];
  CreaseLandmarks *landmarks[3];
  CreaseLabels *labels;
  guint64 labels_stamp;            /* the inputs' stamp for @labels, or 0 */
  gboolean labels_shared;          /* @labels is the caller's map, not a copy */
  CreaseLabelsBefore labels_before;
  gboolean aligned;
  Stage input_image[3], input_landmarks[3], input_labels;

  /* Each image is used only inside its face box (crease-facebox.h), in the box's own
   * coordinates; in aligned mode the boxes are the whole images. */
  CreaseRect box[3];
  Stage box_stage[3];
  CreaseLandmarks *local[CREASE_N_ROLES];   /* landmarks in box coordinates (TE: TN's box) */
  Stage local_stage[CREASE_N_ROLES];
  CreaseRect labels_bounds;                  /* of the painted pixels; width 0 when none */
  Stage labels_bounds_stage;
  /* Aligned mode: the photos' part a run of DaWF alone reads (aligned_region_box). */
  gboolean region_box_wanted;
  CreaseRect region_box;
  Stage region_box_stage;
  CreaseLabels *labels_local;               /* the region map inside the SE box */
  Stage labels_local_stage;

  CreaseImage *yuv[3];              /* inside the boxes. SN, SE: Y only; TN: Y, U, V */
  Stage yuv_stage[3];

  /* doc/algorithm.md §1: the input landmarks after their repairs, and those repairs. */
  CreaseLandmarks *repaired[3];
  GArray *input_repairs[3];
  Stage repair_stage[3];

  double intensity;                 /* of this run (doc/algorithm.md §15) */
  CreaseGeometry geometry;          /* of this run: how V_te is made */
  CreaseLandmarks *landmarks_te;    /* eq. 1's or the tents', scaled by the intensity */
  GPtrArray *transfer_warnings;
  Stage transfer_stage;

  CreaseTopology *topology;
  /* Where the te grid's origin is in the triangulation's frame: the frame reaches past a
   * face box clamped at the photo's edge (run_topology). */
  int topology_dx, topology_dy;
  Stage topology_stage;

  CreaseMesh *mesh[CREASE_N_ROLES];
  Stage mesh_stage[CREASE_N_ROLES];
  /* doc/algorithm.md §3: the landmarks each mesh was placed on after unfolding, the
   * repairs that made, and each mesh's quality (§9). */
  CreaseLandmarks *mesh_landmarks[CREASE_N_ROLES];
  GArray *mesh_repairs[CREASE_N_ROLES];
  int inverted[CREASE_N_ROLES];
  double min_angle[CREASE_N_ROLES];
  CreaseLipLine lip_line;           /* measured on the TN and TE meshes */
  Stage lip_line_stage;
  /* The triangulation the warp and the report use: the topology's with the edges under
   * the meshes' slivers flipped (§3), or NULL when it is the topology's own. */
  CreaseTopology *warp_topology;
  Stage flip_stage;

  CreaseWarpMap *map[3];
  Stage map_stage[3];
  CreaseImage *warped[3];           /* on the te grid, as the mesh put them */
  CreaseRect sources_area;          /* where sn and se were warped; width 0: everywhere */
  Stage warped_stage[3];
  CreaseImage *plane[3];            /* the planes used: warped, then refined */
  Stage plane_stage[3];
  CreaseMouthMode mouth_used;       /* the switches resolved for this run */
  CreaseAlignMode align_used;
  CreaseColourMode colour_used;
  CreaseDetailMode detail_used;
  CreaseLabels *mouth_mask;
  CreaseMouthLight mouth_light;   /* the gain and colour of the fill in mouth_mask */
  Stage mouth_colour_stage;       /* mouth_light's colour, of F_tn */
  Stage mouth_source_colour_stage; /* its source_colour, of F_se */
  CreaseMouthGainFigures mouth_figures;   /* what its gain read */
  Stage mouth_gain_stage[CREASE_MOUTH_GAIN_FIGURES];
  /* The last exact run's F_sn aligned onto F_se, with what it read (run_align). */
  CreaseImage *sn_aligned;
  Stage align_stage, pass_stage;
  CreaseRect align_boxes[CREASE_MAX_REGIONS];   /* the boxes it was aligned on */
  int n_align_boxes, align_boxes_run;            /* align_boxes_run: aligned, not copied */
  /* The plane before it, with its keys, stamp and boxes: a stroke undone or erased back
   * to the boxes it started from finds its alignment here. */
  CreaseImage *sn_aligned_prev;
  Stage align_prev_stage;
  CreaseRect align_prev_boxes[CREASE_MAX_REGIONS];
  int n_align_prev_boxes;
  CreaseDawfSolver *mouth_solver;
  CreaseImage *mouth_source;        /* F_se's box in floats, for the fill (mouth_source) */
  Stage mouth_source_stage;

  CreaseLabels *labels_te;
  Stage labels_stage;
  /* What labels_te was warped from (a reference), and which source pixels each tile of
   * the te grid reads through map[SE] (crease_warp_labels_reach): a dab warps again only
   * the tiles that read where it changed the map. */
  CreaseLabels *labels_warped_from;
  CreaseBox *labels_reach;
  int reach_tiles_x, reach_tiles_y, reach_src_width, reach_src_height;
  guint64 reach_map;                /* map_stage[SE].out the reach was found on */

  float *dist;
  gsize dist_len;
  Stage dist_stage;
  double lambda_r[CREASE_MAX_REGIONS];
  GPtrArray *lambda_warnings;
  Stage lambda_stage;

  float *lambda_map;
  gsize lambda_map_len;
  double lambda_used[CREASE_MAX_REGIONS];
  CreaseParams lambda_params;
  Stage lambda_map_stage;
  /* What dist, lambda_r and lambda_map were made from: labels_te then (a copy of its own),
   * each label's box in it, each region's warning. A dab makes them again only for the
   * labels it changed. */
  CreaseLabels *regions_from;
  CreaseBox regions_boxes[CREASE_MAX_REGIONS];
  char *region_warnings[CREASE_MAX_REGIONS];

  CreaseDawfSolver *solver;
  Stage solver_stage;
  guint64 solver_labels;            /* the map's stamp the solver's BM was found equal to */
  gboolean solver_fresh;            /* built beside the regions stage, not yet used */

  /* doc/algorithm.md §5a: with the folds' detail, sn + D_folds, the plane the methods read
   * for F_se (the plane of F_se itself with all of the detail). */
  CreaseImage *se_folds;
  Stage folds_stage;
  gboolean folds_previewed;         /* se_folds was made by a preview */
  /* Planes made before, with what they read: a stroke undone or erased back finds its
   * D_folds here. A preview's is the first to go, so that those of a stroke's previews
   * (on the unaligned plane) push out no exact run's. */
  CreaseFoldsKept folds_kept[2];
  CreaseRect folds_box;             /* where D_folds is filtered; width 0 when nowhere */
  Stage folds_box_stage;
  CreaseFoldsParams folds_params;
  float *folds_d;                   /* se - sn, the filter's input, kept between runs */
  gsize folds_d_len;
  CreaseFoldsScratch folds_scratch;
  gboolean folds_bm_only;           /* this run reads D_folds only on BM and next to it */
  guint64 folds_read_on;            /* se_folds is right only on BM of this labels stamp; 0: all */

  CreaseImage *y_dawf, *y_eri, *y_vtc, *y_md;
  /* The range bound of the last DaWF solve (crease-pipeline-range.c). */
  float *lambda_map_bounded;
  gsize lambda_map_bounded_len;
  double lambda_bounded[CREASE_MAX_REGIONS];
  CreaseRanges range;
  guint64 range_tn;                 /* the TN plane's stamp @range was measured on */
  guint64 range_labels;             /* and the map's */
  guint8 *skin;                     /* the target's skin on the te grid (crease-skin.h) */
  gsize skin_len;
  guint64 range_skin;               /* local_stage[TE].out @skin and @range were made from */
  double outside_unbounded[CREASE_MAX_REGIONS], outside[CREASE_MAX_REGIONS];
  double lowered[CREASE_MAX_REGIONS];
  GPtrArray *range_warnings;
  Stage dawf_stage, eri_stage, vtc_stage, md_stage;
  double eri_sigma, eri_epsilon;
  double vtc_sigma, vtc_epsilon, vtc_gain[CREASE_MAX_REGIONS];
  double md_sigma, md_epsilon, md_gain, md_width;

  /* Outputs, rewritten in place once no result holds them (see crease_pipeline_writable()). */
  CreaseImage *warp_rgb, *d_src;
  /* the last warp_rgb and d_src but one, rewritten once no result holds them */
  CreaseImage *warp_rgb_spare, *d_src_spare;
  Stage warp_rgb_stage, d_src_stage;
  /* Per method ([0] DaWF, [1] ERI, [2] VTC, [3] MD) two buffers, one of which a result
   * may hold while the other is written; out_rgb and out_d_syn are the last written. */
  CreaseOutBuffer out_buf[4][2];
  CreaseImage *out_rgb[4], *out_d_syn[4];
  CreaseImage *y_scaled[4];                   /* tn + intensity (Y_te - tn), when not 1 */
  CreaseCord out_cord[4], out_cord0[4], out_cord_mapped[4];
  Stage out_stage[4];
  guint64 finite_stamp[4];                    /* the Y of that stamp is finite */
  guint64 finite_tn;                          /* the TN plane of this stamp is finite */
  guint64 out_serial[4];                      /* outputs made of each method */
  CreaseRect out_changed[4];                  /* ... the last one's change (CreaseResult) */
  GArray *bm_pixels;                          /* guint32 indices of BM on the te grid */

  GArray *folded;
  CreaseRole folded_role;
  gboolean previewing;              /* this run is a preview (CREASE_RUN_PREVIEW) */
  gboolean dawf_warm;               /* y_dawf was solved by a preview, maybe warm */
  /* y_dawf holds the TN plane of this stamp off the BM of this map's stamp (0: unknown). */
  guint64 y_dawf_tn, y_dawf_labels;
};

extern const char *const crease_role_names[CREASE_N_ROLES];

/* TRUE when the stage must run: some key differs from last time. Stores the keys. */
gboolean crease_stage_stale (Stage *stage, const guint64 *keys, int n_keys);
void crease_stage_produced (CreasePipeline *p, Stage *stage);
/* Marks a stage that failed, so the next run retries it whatever its keys. */
void crease_stage_invalidate (Stage *stage);
double crease_ms_since (gint64 start);

gboolean crease_pipeline_check_inputs (const CreaseInputs *in, GError **error);
/* The run's intensity as a stage key (its bits). */
guint64 crease_pipeline_intensity_key (const CreasePipeline *p);
CreaseImage *crease_pipeline_writable (CreaseImage **slot, int width, int height,
                                       int channels);
/* The same, but a new image is not cleared: for a caller that writes it whole. */
CreaseImage *crease_pipeline_writable_unset (CreaseImage **slot, int width, int height,
                                             int channels);
/* crease_pipeline_writable_unset(); *@kept tells whether it is the image that was in
 * @slot, pixels as they were (when not, the caller writes it whole). */
CreaseImage *crease_pipeline_writable_kept (CreaseImage **slot, int width, int height,
                                            int channels, gboolean *kept);
/* @n floats in *@slot (of *@len floats), kept when the size is the same (its contents
 * then are the last run's): no fresh pages per run. New ones are not cleared: every
 * caller writes them whole when they are new (a kept map is not new). */
float *crease_pipeline_floats (float **slot, gsize *len, gsize n);

/* crease-pipeline-warp.c: the maps whose meshes changed, then the planes whose map or
 * photo changed, with labels_te between F_tn's and the sources' (a preview of DaWF alone
 * warps those only where it reads them). */
void crease_pipeline_run_warps (CreasePipeline *p, CreaseRunFlags flags, CreaseResult *result);
/* labels_te and bm_pixels: the region map warped to the te grid (a copy in aligned mode). */
void crease_pipeline_run_labels (CreasePipeline *p, CreaseRunFlags flags, CreaseResult *result);
/* Whether a run of @flags keeps labels_te as it is (a drag's preview). */
gboolean crease_pipeline_labels_held (const CreasePipeline *p, CreaseRunFlags flags);
void crease_pipeline_labels_free (CreasePipeline *p);
/* The map as it was inside @box (clipped to the tiles saved): @labels now, where no
 * tile was saved. */
CreaseLabels *crease_labels_before_crop (const CreaseLabelsBefore *b, const CreaseLabels *labels,
                                         const CreaseRect *box);
void crease_labels_before_clear (CreaseLabelsBefore *b);
/* crease-pipeline-regions.c: dist, lambda_r and lambda_map of labels_te (doc/algorithm.md
 * §5), made again for the labels that changed since the last run. */
void crease_pipeline_run_regions (CreasePipeline *p, const CreaseParams *params,
                                  CreaseResult *result);
void crease_pipeline_regions_free (CreasePipeline *p);

/* From the warped planes to the planes used (crease-pipeline-refine.c): F_se as warped,
 * F_sn densely aligned onto it, F_tn with its opened mouth filled. */
void crease_pipeline_resolve_switches (CreasePipeline *p, const CreaseParams *params,
                                       CreaseResult *result);
gboolean crease_pipeline_run_refine (CreasePipeline *p, CreaseRunFlags flags,
                                     CreaseResult *result, GError **error);
void crease_pipeline_refine_free (CreasePipeline *p);

void crease_pipeline_run_outputs (CreasePipeline *p, CreaseResult *result);
void crease_pipeline_out_buffers_free (CreaseOutBuffer buffers[2]);
/* Drops every output buffer and spare, for a new target photo. */
void crease_pipeline_outputs_forget (CreasePipeline *p);
/* A Y_te with a pixel that is not finite is an error naming @method, never an output.
 * Method @m's (an out_stage index) Y of stamp @stamp (its stage's; 0: unknown) is read
 * once. */
gboolean crease_pipeline_check_finite (CreasePipeline *p, int m, const CreaseImage *y,
                                       guint64 stamp, const char *method, GError **error);
/* crease-pipeline-rivals.c: VTC and MD (doc/algorithm.md §13, §14) when @methods asks,
 * on the F_se plane @se that DaWF and ERI read (F_se's own or p->se_folds). */
/* D_folds of the source pair (or the plane se itself under --detail all), kept between runs
 * while what it read is unchanged; crease-pipeline-folds.c. */
const CreaseImage *crease_pipeline_run_folds (CreasePipeline *p, CreaseResult *result);
/* The box D_folds is filtered on, NULL when it is nowhere or the detail is all. */
const CreaseRect *crease_pipeline_folds_box (CreasePipeline *p);
/* Drops D_folds and the planes kept, for new photos. */
void crease_pipeline_folds_forget (CreasePipeline *p);
gboolean crease_pipeline_run_rivals (CreasePipeline *p, CreaseMethods methods,
                                     const CreaseParams *params, const CreaseImage *se,
                                     CreaseResult *result, GError **error);
void crease_pipeline_rivals_free (CreasePipeline *p);

/* The scales of D_folds (doc/algorithm.md §5a) for the next runs, for the probe's sweep;
 * crease_folds_params_init()'s by default. */
void crease_pipeline_set_folds_params (CreasePipeline *p, const CreaseFoldsParams *params);

/* crease-pipeline-range.c (doc/algorithm.md §5): after a DaWF solve into @y with
 * p->lambda_map (from @sn, @se, @tn), bounds each automatic lambda_r so that the result stays in the target's
 * range (with landmarks only; @params' overrides are never bounded), solving again when one
 * is lowered, and measures what is outside. */
gboolean crease_pipeline_bound_range (CreasePipeline *p, const CreaseParams *params,
                                      const float *sn, const float *se, const float *tn,
                                      CreaseImage *y, GError **error);
/* The target's ranges the bound reads (the labels and the TN plane only), measured ahead
 * of it: kept for crease_pipeline_bound_range() until either changes. */
void crease_pipeline_measure_ranges (CreasePipeline *p);
/* Copies the bound's lambda_r, ranges and warnings of the last solve into @result. */
void crease_pipeline_report_range (CreasePipeline *p, CreaseResult *result);
void crease_pipeline_range_free (CreasePipeline *p);

/* crease-pipeline-repair.c: the §1 repair of each input's landmarks (stage keyed by
 * its landmarks and photo), one mesh placed and unfolded (§3), the triangulation the
 * warp uses (the flips under the slivers, a stage keyed by the meshes), what the result tells
 * of both (§9), and the geometry's cleanup. */
gboolean crease_pipeline_run_repairs (CreasePipeline *p, CreaseResult *result,
                                      GError **error);
gboolean crease_pipeline_place_mesh (CreasePipeline *p, CreaseRole role,
                                     const CreaseLandmarks *landmarks,
                                     const guint64 *keys, GError **error);
void crease_pipeline_flip_slivers (CreasePipeline *p);
const CreaseTopology *crease_pipeline_warp_topology (CreasePipeline *p);
void crease_pipeline_report_geometry (CreasePipeline *p, CreaseResult *result);
void crease_pipeline_drop_repairs (CreasePipeline *p);
void crease_pipeline_run_image_only_outputs (CreasePipeline *p, CreaseMethods asked,
                                             CreaseResult *result);

G_END_DECLS
