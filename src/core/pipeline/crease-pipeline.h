/* SPDX-License-Identifier: GPL-3.0-or-later */
/* The staged, cached job: document -> V_te -> meshes -> planes on the te grid -> regions ->
 * factorisation -> solve -> RGB -> CorD (doc/algorithm.md). */
#pragma once

#include <gio/gio.h>

#include "crease-labels.h"
#include "crease-labels-log.h"
#include "crease-lip-line.h"
#include "crease-landmarks.h"
#include "crease-metrics.h"
#include "crease-range.h"
#include "crease-regions.h"
#include "crease-repair.h"

G_BEGIN_DECLS

typedef enum {
  CREASE_METHOD_DAWF = 1 << 0,
  CREASE_METHOD_ERI = 1 << 1,
  CREASE_METHOD_WARP = 1 << 2,   /* the deformed target alone; always computed */
  CREASE_METHOD_VTC = 1 << 3,    /* doc/algorithm.md §13 */
  CREASE_METHOD_MD = 1 << 4,     /* doc/algorithm.md §14 */
} CreaseMethods;

/* The four wrinkle mappings, in the order the paper's Table I and Fig. 7 compare them
 * (ERI, VTC, MD, DaWF), and their count. */
#define CREASE_N_MAPPINGS 4
extern const CreaseMethods crease_mappings[CREASE_N_MAPPINGS];
/* @method's place in crease_mappings, or -1 (the warp, or not one method). */
int crease_mapping_index (CreaseMethods method);
/* The CLI's and report's name of @method ("dawf", "eri", "vtc", "md", "warp"); the
 * display name ("DaWF", "ERI", "VTC", "MD", "warp"). */
const char *crease_method_name (CreaseMethods method);
const char *crease_method_label (CreaseMethods method);
/* The method named @name (as crease_method_name () writes it), or FALSE. */
gboolean crease_method_parse (const char *name, CreaseMethods *method);

typedef enum {
  CREASE_ROLE_SN,   /* source neutral */
  CREASE_ROLE_SE,   /* source expression */
  CREASE_ROLE_TN,   /* target neutral */
  CREASE_ROLE_TE,   /* the result */
  CREASE_N_ROLES
} CreaseRole;

/* English name of a role ("source neutral", ...), for messages. */
const char *crease_role_name (CreaseRole role);

/* The improvements beyond the paper (doc/algorithm.md §10, §5a), each with a switch
 * back to it. AUTO, the default, is the improvement when the run has landmarks (synth,
 * the editor) and the paper in aligned mode (doc/algorithm.md §8), so that `map --aligned` stays
 * the paper exactly. */
typedef enum {
  CREASE_MOUTH_AUTO,
  CREASE_MOUTH_TARGET,   /* the paper: the target's own lips, stretched */
  CREASE_MOUTH_SOURCE,   /* an opened mouth filled from F_se, blended in the gradient domain */
} CreaseMouthMode;

typedef enum {
  CREASE_ALIGN_AUTO,
  CREASE_ALIGN_OFF,      /* the paper: D_src on the mesh-warped pair */
  CREASE_ALIGN_ON,       /* a dense smooth flow refines F_sn onto F_se first */
} CreaseAlignMode;

typedef enum {
  CREASE_COLOUR_AUTO,
  CREASE_COLOUR_LUMA,        /* the paper: Y mapped, the target's U, V kept */
  CREASE_COLOUR_KEEP_CHROMA, /* the target's RGB scaled, its chromaticity kept */
} CreaseColourMode;

typedef enum {
  CREASE_DETAIL_AUTO,
  CREASE_DETAIL_ALL,         /* the paper: all of D_src mapped */
  CREASE_DETAIL_FOLDS,       /* only D_src's elongated folds and smooth shading */
} CreaseDetailMode;

/* How V_te is made from the three landmark sets: eq. 1's per-part box scaling as the paper
 * writes it (doc/algorithm.md §2), Crease's tent transfer (doc/algorithm.md §13, after the
 * idea of VTC's abstract, not its formulas), or eq. 1's scaling applied to the motion
 * (doc/algorithm.md §2.4, the motion form). Everything after V_te is the same for all. */
typedef enum {
  CREASE_GEOMETRY_DAWF,
  CREASE_GEOMETRY_TENT,
  CREASE_GEOMETRY_MOTION,
} CreaseGeometry;

/* "dawf", "tent", "motion" (the CLI's, the project file's and the report's names); the
 * display names "DaWF", "Tent", "Motion"; and the geometry named @name, or FALSE. */
const char *crease_geometry_name (CreaseGeometry geometry);
const char *crease_geometry_label (CreaseGeometry geometry);
gboolean crease_geometry_parse (const char *name, CreaseGeometry *geometry);

/* Names as the CLI, the report and project files write them ("auto" for AUTO). */
const char *crease_mouth_mode_name (CreaseMouthMode mode);
const char *crease_align_mode_name (CreaseAlignMode mode);
const char *crease_colour_mode_name (CreaseColourMode mode);
const char *crease_detail_mode_name (CreaseDetailMode mode);
/* The mode named @name (not "auto"), or FALSE when there is none of that name. */
gboolean crease_mouth_mode_parse (const char *name, CreaseMouthMode *mode);
gboolean crease_align_mode_parse (const char *name, CreaseAlignMode *mode);
gboolean crease_colour_mode_parse (const char *name, CreaseColourMode *mode);
gboolean crease_detail_mode_parse (const char *name, CreaseDetailMode *mode);

typedef struct {
  double d0;            /* doc/algorithm.md §5 attenuation width, default 5; 0 = off */
  double eri_sigma;     /* doc/algorithm.md §6, default 1 */
  double eri_epsilon;   /* doc/algorithm.md §6, default 1 */
  double md_gain;       /* doc/algorithm.md §14 λ_k, default 1 */
  double md_width;      /* doc/algorithm.md §14 w_db, default 1 (RMS radii) */
  /* doc/algorithm.md §15: the share of the expression shown, default 1 (the photos'
   * own); 0 is the target neutral. */
  double intensity;
  /* Per region: NAN uses lambda_r from the photos, a number replaces it. */
  double lambda_override[CREASE_MAX_REGIONS];
  CreaseMouthMode mouth;      /* AUTO by default, see above */
  CreaseAlignMode align_source;
  CreaseColourMode colour;
  CreaseDetailMode detail;
  CreaseGeometry geometry;    /* MOTION by default; DAWF is the paper */
} CreaseParams;

void crease_params_init (CreaseParams *params);

/* The one rule for parameters, used by the CLI, the project loader, the editor and the
 * pipeline itself. The paper is silent on ranges (doc/algorithm.md §5, §6); these keep every
 * value finite through the solve (tested at both ends of each range):
 *   d0       [0, 10000] px: 0 turns the attenuation off; 10000 is the side of the
 *            largest image (CREASE_MAX_PIXELS), beyond which λ_r(d) is ~0 everywhere;
 *   σ        [0, 100] px: 0 is the raw ratio; the kernel reaches 4σ = 400 px;
 *   ε        [1e-6, 255] grey levels: ε > 0 keeps a black pixel from dividing by 0, and
 *            1e-6 (a normal float) bounds the ratio (255 + ε) / ε to about 2.6e8;
 *   λ        [0, 255]: the largest a measured λ_r can be (CE ≤ 255 over CE_s ≥ 1); a
 *            negative λ would invert the wrinkles;
 *   MD λ_k   [0, 255]: as λ, the gain of the ratio's deviation from 1;
 *   MD w_db  [0.01, 100] RMS radii: below 0.01 only a region's centre pixel keeps its
 *            wrinkles (w < e^-5000 a radius away); at 100, w > 0.9999 over any region;
 *   intensity [0, 1.5]: the expression scaled about the neutral (doc/algorithm.md §15):
 *            0 is the target neutral, 1 the source's own expression, 1.5 an
 *            exaggeration by half. */
typedef enum {
  CREASE_PARAM_D0,
  CREASE_PARAM_ERI_SIGMA,
  CREASE_PARAM_ERI_EPSILON,
  CREASE_PARAM_LAMBDA,
  CREASE_PARAM_MD_GAIN,
  CREASE_PARAM_MD_WIDTH,
  CREASE_PARAM_INTENSITY,
} CreaseParam;

#define CREASE_D0_MAX 10000.0
#define CREASE_ERI_SIGMA_MAX 100.0
#define CREASE_ERI_EPSILON_MIN 1e-6
#define CREASE_ERI_EPSILON_MAX 255.0
#define CREASE_LAMBDA_MAX 255.0
#define CREASE_MD_WIDTH_MIN 0.01
#define CREASE_MD_WIDTH_MAX 100.0
#define CREASE_INTENSITY_MAX 1.5

/* The range of @param. */
void crease_param_range (CreaseParam param, double *min, double *max);
/* Checks @value against the range of @param; @name is how the caller's user knows it
 * ("--d0", "the parameter “d0”", "the lambda of region 3"). CREASE_ERROR_FAILED names
 * it, the value (%g) and the range. */
gboolean crease_param_check (CreaseParam param, double value, const char *name,
                             GError **error);
/* Strict decimal parsing: digits, one sign, a point, an exponent; no blanks, hex, "inf",
 * "nan" or trailing characters. FALSE when @text is not such a finite number. */
gboolean crease_parse_number (const char *text, double *value);
/* crease_parse_number () then crease_param_check (), naming @name and @text. */
gboolean crease_param_parse (CreaseParam param, const char *text, const char *name,
                             double *value, GError **error);
/* Every parameter of @params (NAN λ overrides are "not set" and pass). */
gboolean crease_params_check (const CreaseParams *params, GError **error);

/* What the pipeline reads. Images are RGB, shared by reference; the rest is owned. With
 * all three landmark sets NULL the images are taken as aligned (doc/algorithm.md §8): same size,
 * in correspondence, and the label map on that grid. */
typedef struct {
  CreaseImage *image[3];           /* indexed by CreaseRole SN, SE, TN */
  CreaseLandmarks *landmarks[3];
  CreaseLabels *labels;            /* painted on F_se */
  CreaseParams params;
  /* 0, or a number from crease_labels_stamp_new() that names this content of @labels:
   * the same stamp again means the same map, which then need not be compared. Whoever
   * sets it takes a new one for every change of @labels. */
  guint64 labels_stamp;
  /* NULL, or the map's recent changes up to @labels_stamp (borrowed): a reader holding
   * the map of an older stamp copies only the rectangle changed since. */
  const CreaseLabelsLog *labels_log;
} CreaseInputs;

/* A stamp never given before in this process. */
guint64 crease_labels_stamp_new (void);

void crease_inputs_init (CreaseInputs *inputs);
/* Fills @dest with new references to @src's images and copies of everything else; the
 * copy has no stamp and no log (its map may be changed). */
void crease_inputs_copy (const CreaseInputs *src, CreaseInputs *dest);
void crease_inputs_clear (CreaseInputs *inputs);
gboolean crease_inputs_aligned (const CreaseInputs *inputs);
/* For a batch run that reads its photos once: replaces the two source photos by their
 * face boxes (compact, as the pipeline would crop them), moving their landmarks and the
 * region map into the boxes, so that the whole source frames need not stay in memory.
 * The result is the same as without. Does nothing to inputs the pipeline would refuse
 * (it then says why) or in aligned mode. */
void crease_inputs_crop_sources (CreaseInputs *inputs);

/* Loads the three photos @paths (SN, SE, TN) into @inputs compact, side by side. When
 * @inputs already holds the landmarks and the region map, the two sources are decoded
 * only in their face boxes (crease_photo_decode(): of a JPEG, only those rows and
 * columns), with the landmarks and map moved into them: the same inputs as loading
 * them whole then crease_inputs_crop_sources(). Errors as crease_image_load_compact(),
 * the first in role order; on failure @inputs' images are left unset. */
gboolean crease_inputs_load_photos (CreaseInputs *inputs, const char *const paths[3],
                                    GError **error);

typedef struct {
  char *stage;
  double ms;
} CreaseTiming;

/* Everything one run produces, on the F_te grid. Owned by the caller. The te grid is the
 * target's face box (crease-facebox.h): @width × @height pixels of F_tn at (@frame_x,
 * @frame_y); the whole result is F_tn (@target) with the te grid's image pasted there
 * (crease_result_paste(), crease_result_save()). In aligned mode the grid is the whole
 * frame. */
typedef struct {
  int width;
  int height;
  int frame_x, frame_y;            /* where the te grid lies in F_tn */
  int frame_width, frame_height;   /* F_tn's size */
  CreaseImage *target;             /* F_tn itself, a reference (either kind) */
  CreaseMethods methods;
  CreaseLandmarks *landmarks_te;   /* in F_tn's coordinates; NULL in aligned mode */
  CreaseLabels *labels;            /* the region map resampled onto the te grid */
  CreaseImage *warp;               /* RGB: F_tn deformed, no wrinkle mapping */
  CreaseImage *dawf;               /* RGB, or NULL when not asked for */
  CreaseImage *eri;                /* RGB, or NULL when not asked for */
  CreaseImage *vtc;                /* RGB, or NULL when not asked for */
  CreaseImage *md;                 /* RGB, or NULL when not asked for */
  CreaseImage *d_src;              /* 1 channel: se - sn */
  CreaseImage *d_syn_dawf;         /* 1 channel: Y_te - tn, or NULL */
  CreaseImage *d_syn_eri;          /* 1 channel, or NULL */
  CreaseImage *d_syn_vtc, *d_syn_md;
  CreaseCord cord_dawf, cord0_dawf;
  CreaseCord cord_eri, cord0_eri;
  CreaseCord cord_vtc, cord0_vtc;
  CreaseCord cord_md, cord0_md;
  /* doc/algorithm.md §7: CorD against the detail mapped, D_folds under --detail folds
   * (eq. 7 compares with all of D_src, the skin left out included); the same as cord_*
   * under --detail all. */
  CreaseCord cord_mapped_dawf, cord_mapped_eri, cord_mapped_vtc, cord_mapped_md;
  double vtc_gain[CREASE_MAX_REGIONS];   /* VTC's c_r (doc/algorithm.md §13) */
  double lambda[CREASE_MAX_REGIONS];   /* the lambda_r used (after overrides and the bound) */
  /* doc/algorithm.md §5, the range bound (DaWF runs): eq. 6's lambda_r, the target's range
   * around each region, and the share of each region's pixels outside it with eq. 6's
   * lambda_r and with the lambda_r used. */
  double lambda_unbounded[CREASE_MAX_REGIONS];
  CreaseRanges range;
  double outside_unbounded[CREASE_MAX_REGIONS], outside[CREASE_MAX_REGIONS];
  /* The share of each region's pixels whose lambda the dip lowered below lambda_r. */
  double lowered[CREASE_MAX_REGIONS];
  gsize unknowns;
  int components;
  /* The switches as they were applied (never AUTO). */
  CreaseMouthMode mouth;
  CreaseAlignMode align_source;
  CreaseColourMode colour;
  CreaseDetailMode detail;
  CreaseGeometry geometry;         /* how V_te was made (landmark runs) */
  double intensity;                /* the expression's share applied (doc/algorithm.md §15) */
  CreaseLabels *mouth_mask;        /* 1 where the mouth was filled from F_se, or NULL */
  double mouth_gain;               /* the fill's gain (crease_mouth_fill_gain()), NaN: none */
  double mouth_colour;             /* the share of F_se's colour it keeps
                                    * (crease_mouth_target_colour()), NaN: none */
  double mouth_source_colour;      /* the share of colour F_se shows
                                    * (crease_mouth_source_colour()), NaN: none */
  /* Per mapping (by crease_mapping_index()), what its RGB image and D_syn changed: its
   * pipeline numbers the outputs of each method (@serial, 0: not known), and @changed is
   * the te-grid box out of which this output is its previous one's, to the bit (width 0:
   * none). A reader that saw every output since knows what it must look at again. */
  guint64 out_serial[CREASE_N_MAPPINGS];
  CreaseRect out_changed[CREASE_N_MAPPINGS];
  GArray *timings;                 /* of CreaseTiming, in stage order */
  GPtrArray *warnings;             /* of char * */
  /* doc/algorithm.md §1, §3, §9: every repair made (CreaseRepair; empty when none), the
   * input landmarks with every repair of their image applied (indexed by role SN, SE,
   * TN; NULL in aligned mode), and
   * the quality of the four meshes used (0 inverted in any result; min angle NAN in
   * aligned mode). */
  GArray *repairs;
  CreaseLandmarks *landmarks_used[3];
  int mesh_inverted;
  double mesh_min_angle_deg;
  /* doc/algorithm.md §9, the lip line: how much more the result's lip arcs turn than the
   * target's (NAN in aligned mode). */
  CreaseLipLine lip_line;
} CreaseResult;

/* @result's RGB image, D_syn and CorD, CorD₀ of one of the four mappings (each nullable
 * out; NULL images when the method was not asked for). */
void crease_result_method (const CreaseResult *result, CreaseMethods method,
                           CreaseImage **rgb, CreaseImage **d_syn, const CreaseCord **cord,
                           const CreaseCord **cord0);

/* @result's CorD against the detail mapped for one of the four mappings, or NULL. */
const CreaseCord *crease_result_cord_mapped (const CreaseResult *result, CreaseMethods method);

/* Returns (transfer full) an empty result (for tests and readers of saved results). */
CreaseResult *crease_result_new (void);
void crease_result_free (CreaseResult *result);
/* Returns (transfer full) a result equal to @result that shares its images, maps and
 * arrays (none changes once a result is handed on) and copies its landmarks: for a
 * thread that reads it while the owner frees @result. */
CreaseResult *crease_result_share (const CreaseResult *result);
/* Returns (transfer full) the whole result for @image, one of @result's te-grid images:
 * F_tn with @image pasted at the te grid (RGB), or @image at the te grid with 0 around
 * it (1 channel: D_src, D_syn). Float, F_tn's size. */
CreaseImage *crease_result_paste (const CreaseResult *result, const CreaseImage *image);
/* Returns (transfer full) @result->labels on F_tn's frame, 0 outside the te grid. */
CreaseLabels *crease_result_paste_labels (const CreaseResult *result);
/* Writes F_tn with the RGB te-grid @image pasted in, as crease_image_save() does, without
 * a float copy of the frame. */
gboolean crease_result_save (const CreaseResult *result, const CreaseImage *image,
                             const char *path, GError **error);
/* The file crease_result_save() would write, in memory. Returns (transfer full) or NULL. */
GBytes *crease_result_encode (const CreaseResult *result, const CreaseImage *image,
                              const char *path, GError **error);
/* crease_result_encode(), taking over what @draft (crease_result_draft_start(), may be
 * NULL) has deflated of F_tn meanwhile. */
GBytes *crease_result_encode_drafted (const CreaseResult *result, const CreaseImage *image,
                                      const char *path, CreasePngDraft *draft,
                                      GError **error);
/* crease_result_encode_drafted(), but a JPEG @path with a JPEG target file @target_path
 * (NULL: unknown; the file F_tn was loaded from) is made from that file's own
 * coefficients, the face's blocks alone encoded again (crease_image_encode_pasted_jpeg()).
 * Any other target is encoded whole. */
GBytes *crease_result_encode_from (const CreaseResult *result, const CreaseImage *image,
                                   const char *path, const char *target_path,
                                   CreasePngDraft *draft, GError **error);
/* crease_result_save(), through crease_result_encode_from() (atomic). */
gboolean crease_result_save_from (const CreaseResult *result, const CreaseImage *image,
                                  const char *path, const char *target_path, GError **error);
/* For a PNG result of @inputs (landmark mode; NULL otherwise, or for another @path):
 * starts deflating F_tn's rows away from its landmarks while the pipeline runs. */
CreasePngDraft *crease_result_draft_start (const CreaseInputs *inputs, const char *path);
/* Adds @ms to the stage named @stage, appending it if new. */
void crease_result_add_timing (CreaseResult *result, const char *stage, double ms);
double crease_result_total_ms (const CreaseResult *result);

typedef enum {
  CREASE_RUN_EXACT = 0,
  /* During a landmark drag: when only landmarks changed since the last run, keep the
   * te-grid region map (so BM, and with it the factorisation, is kept) instead of
   * re-warping it. The planes are still re-warped, so the preview follows the drag;
   * an EXACT run on release re-warps the region map. The dense alignment of the source
   * pair (CreaseAlignMode) is not run either: a preview uses the last exact run's while
   * what it read is unchanged, else none, and the run on release aligns again. */
  CREASE_RUN_PREVIEW = 1 << 0,
  /* For a batch run that writes one image: only the asked methods' RGB images and CorD
   * are made; the warp (unless CREASE_METHOD_WARP is asked), D_src and D_syn stay NULL. */
  CREASE_RUN_IMAGE_ONLY = 1 << 1,
  /* Every image used whole, as before face boxes (the te grid is all of F_tn): for
   * comparing the two in tests. Slower, and memory grows with the frame. */
  CREASE_RUN_WHOLE_FRAME = 1 << 2,
} CreaseRunFlags;

typedef struct _CreasePipeline CreasePipeline;

/* Returns (transfer full) a pipeline with empty caches. Use one from one thread at a time. */
CreasePipeline *crease_pipeline_new (void);
void crease_pipeline_free (CreasePipeline *pipeline);

/* Runs every stage whose inputs changed since the last run and reuses the rest: a
 * landmark move re-runs from the transfer but keeps the factorisation; a stroke re-runs
 * from the labels; a change of d0 or lambda only the right-hand side. Checks sizes and
 * landmarks up front. Fails with a CREASE_ERROR naming what is wrong; on
 * CREASE_ERROR_FOLD, crease_pipeline_folded() tells where. @cancellable is checked
 * between stages and, in the DaWF solve, between multigrid cycles and components
 * (G_IO_ERROR_CANCELLED; the pipeline stays usable). Returns (transfer full) or NULL. */
CreaseResult *crease_pipeline_run (CreasePipeline *pipeline, const CreaseInputs *inputs,
                                   CreaseMethods methods, CreaseRunFlags flags,
                                   GCancellable *cancellable, GError **error);

/* After a run that failed with CREASE_ERROR_FOLD (a fold no change under 0.15 × IOD
 * removes, doc/algorithm.md §3): the mesh that folded (@role) and the landmark indices
 * that cause it (a GArray of int, owned by the pipeline). NULL after a run that did not
 * fail so. */
const GArray *crease_pipeline_folded (CreasePipeline *pipeline, CreaseRole *role);

/* Once idle after an exact run: factorises, on a thread of its own, the DaWF components
 * that the next re-solve (a d0 or λ change, a drag's preview) would factorise
 * (crease_dawf_solver_factorise_idle), so that its first preview does not. Returns at
 * once; a run meanwhile waits for none of it. @cancellable (nullable) stops it before its
 * next component. */
void crease_pipeline_factorise_idle (CreasePipeline *pipeline, GCancellable *cancellable);

/* From now on @pipeline keeps a reference to the region map of its inputs instead of a
 * copy. The caller then writes a map it passed only in place, and each time first calls
 * crease_pipeline_labels_will_change() with the box it writes, so that the pipeline can
 * tell at its next run what changed (it keeps those tiles as they were). The editor's
 * worker does: a third frame-sized map at 4000 × 3000 is 12 MB. */
void crease_pipeline_share_labels (CreasePipeline *pipeline);
void crease_pipeline_labels_will_change (CreasePipeline *pipeline, const CreaseLabels *labels,
                                         const CreaseRect *box);

G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseResult, crease_result_free)
G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreasePipeline, crease_pipeline_free)

G_END_DECLS
