/* SPDX-License-Identifier: GPL-3.0-or-later */
/* doc/algorithm.md §3: the shared triangulation, elastic placement of each image's mesh, fold
 * checks. */
#pragma once

#include "crease-landmarks.h"

G_BEGIN_DECLS

typedef enum {
  CREASE_VERTEX_LANDMARK,   /* a hard constraint: the image's landmark */
  CREASE_VERTEX_FRAME,      /* on F_tn's border; fixed where the carried base mesh puts it */
  CREASE_VERTEX_CURVE,      /* on an outer lip's curve between two landmarks: a fixed blend
                             * of the image's landmarks */
  CREASE_VERTEX_INTERIOR,   /* placed by the elastic solve */
} CreaseVertexKind;

/* The one triangulation topology shared by sn, se, tn and te (doc/algorithm.md §3). Vertex i for
 * i < n_landmarks is landmark i; then the frame vertices; then the lip-curve ones; then
 * the interior ones.
 * Triangles are oriented so that crease_triangle_area() is positive on the base mesh.
 * Immutable once built apart from its private solver cache: use one topology from one
 * thread at a time. */
typedef struct _CreaseTopologyPrivate CreaseTopologyPrivate;
typedef struct {
  int n_vertices;
  int n_landmarks;
  CreaseVertexKind *kind;     /* n_vertices */
  CreasePoint *rest;          /* n_vertices: the base positions on F_tn */
  int rest_width;             /* F_tn's size */
  int rest_height;
  int n_triangles;
  int *triangles;             /* 3 * n_triangles vertex indices */
  CreaseTopologyPrivate *priv;
} CreaseTopology;

/* A mesh: the topology's vertices placed on one image. */
typedef struct {
  int n_vertices;
  CreasePoint *vertices;
} CreaseMesh;

/* Signed area of triangle t of @vertices; positive for every triangle of the base mesh
 * (the orientation convention of the topology), so <= 0 means folded or degenerate. */
double crease_triangle_area (const CreaseTopology *topology, const CreasePoint *vertices,
                             int t);

/* Builds the base triangulation on F_tn (doc/algorithm.md §3): Delaunay on @tn's landmarks plus
 * the image frame points, refined with interior vertices so that no edge is longer than about IOD
 * / 10. Fails with CREASE_ERROR_LANDMARKS where landmarks coincide or lie outside the image.
 * Returns (transfer full). */
CreaseTopology *crease_topology_build (const CreaseLandmarks *tn, int width, int height,
                                       GError **error);

typedef enum {
  CREASE_TOPOLOGY_PLAIN = 0,
  /* Vertices on the outer lips' curves (doc/algorithm.md §3, "the lips' edges"): what
   * crease_topology_build() does. */
  CREASE_TOPOLOGY_LIP_CURVES = 1 << 0,
} CreaseTopologyFlags;

/* crease_topology_build() with the choice of @flags. */
CreaseTopology *crease_topology_build_full (const CreaseLandmarks *tn, int width, int height,
                                            CreaseTopologyFlags flags, GError **error);
void crease_topology_free (CreaseTopology *topology);

/* How the base mesh is carried onto an image before the elastic solve
 * (doc/algorithm.md §3: each image's rest mesh is its own). */
typedef enum {
  /* The image is F_tn's own grid (tn, te): frame vertices stay where they rest. */
  CREASE_MESH_TARGET_GRID,
  /* Another image (sn, se): the base mesh moved by the least-squares similarity of its
   * landmarks onto the image's; frame vertices stay where that puts them. */
  CREASE_MESH_OWN_REST,
} CreaseMeshRest;

/* Places @topology on one image: landmark vertices at @landmarks, the other vertices at
 * the base mesh carried by @rest plus the displacement that minimises the elastic energy
 * (one sparse system, factorised once per topology and kept). Fails with
 * CREASE_ERROR_FOLD when a triangle folds, naming @what (e.g. "result") and the
 * landmarks that cause it. Returns (transfer full) or NULL. */
CreaseMesh *crease_mesh_place (CreaseTopology *topology, const CreaseLandmarks *landmarks,
                               CreaseMeshRest rest, const char *what, GError **error);
/* The same placement without the fold check (crease_mesh_place is this followed by
 * crease_mesh_check). */
CreaseMesh *crease_mesh_place_unchecked (CreaseTopology *topology,
                                         const CreaseLandmarks *landmarks,
                                         CreaseMeshRest rest, GError **error);

/* The most an unfolding may move a landmark, in eye distances (doc/algorithm.md §3). */
#define CREASE_MESH_UNFOLD_LIMIT_IOD 0.15

/* doc/algorithm.md §3: where @mesh (placed from @landmarks with @rest) folds, moves the
 * offending landmark vertices only, by the least change that unfolds it (every other
 * vertex follows by the elastic solve); @landmarks and @mesh are updated in place.
 * Returns TRUE when nothing folded or the change found moves no landmark further than
 * @limit_px. Else fails with CREASE_ERROR_FOLD naming @what and the landmarks, leaves
 * both unchanged, and appends the landmarks to blame to @folded (nullable). */
gboolean crease_mesh_unfold (CreaseTopology *topology, CreaseMesh *mesh,
                             CreaseLandmarks *landmarks, CreaseMeshRest rest,
                             double limit_px, const char *what, GArray *folded,
                             GError **error);

/* The number of folded or degenerate triangles of @mesh (area <= 0) and its smallest
 * triangle angle in degrees (0 for a degenerate one). */
void crease_mesh_quality (const CreaseTopology *topology, const CreaseMesh *mesh,
                          int *inverted, double *min_angle_deg);

/* doc/algorithm.md §3, "Slivers of the result": a triangle with an angle under this on a
 * mesh has its edges looked at for a flip. */
#define CREASE_FLIP_BELOW_DEG 1.0

/* The triangulation a warp between @meshes uses (@n_meshes, all placed on @topology): a
 * copy of @topology (its vertices, elastic model and solver the same, so that a mesh
 * placed on it is placed as on @topology) where each triangle with an angle under
 * CREASE_FLIP_BELOW_DEG on one of the meshes has the edge flipped whose quad's other
 * diagonal gives the two triangles a larger smallest angle, over all the meshes, than
 * the pair had; both new triangles are then positive on every mesh, so a warp between
 * any two of them stays one to one. The lip rings' edges (the outer lip's chain and the
 * inner lip's ring) are not flipped. NULL when no edge is flipped. @n_flipped
 * (nullable) gets the number of flips. Returns (transfer full). */
CreaseTopology *crease_topology_flip_slivers (const CreaseTopology *topology,
                                              const CreaseMesh *const *meshes,
                                              int n_meshes, int *n_flipped);

CreaseMesh *crease_mesh_copy (const CreaseMesh *mesh);
void crease_mesh_free (CreaseMesh *mesh);

/* Checks every triangle of @mesh; on a fold fails as crease_mesh_place does. When
 * @folded_landmarks is not NULL, the landmark indices nearest to each folded triangle
 * are appended to it (a GArray of int), for the editor to show in red. */
gboolean crease_mesh_check (const CreaseTopology *topology, const CreaseMesh *mesh,
                            const char *what, GArray *folded_landmarks, GError **error);

G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseTopology, crease_topology_free)
G_DEFINE_AUTOPTR_CLEANUP_FUNC (CreaseMesh, crease_mesh_free)

G_END_DECLS
