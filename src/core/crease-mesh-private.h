/* SPDX-License-Identifier: GPL-3.0-or-later */
/* Private to the mesh and warp units and their tests: the steps behind the public calls. */
#pragma once

#include "crease-mesh.h"

G_BEGIN_DECLS

/* The elastic solve alone: @vertices (n_vertices of @topology) holds the landmark and
 * frame positions; the interior ones are overwritten with rest + the displacement that
 * minimises the bi-Laplacian energy (see crease-mesh-place.c) given the known ones. */
gboolean crease_mesh_solve_interior (CreaseTopology *topology, CreasePoint *vertices,
                                     GError **error);

/* Whether the edge between vertices @a and @b lies inside a closed feature (between two
 * of its landmarks, or with its midpoint inside its ring), exempt from IOD / 10. */
gboolean crease_topology_exempt_edge (const CreaseTopology *topology, int a, int b);

/* The longest edge of @topology's rest mesh, the exempt ones excepted, and the bound
 * the build refined it to. */
double crease_topology_max_edge (const CreaseTopology *topology, double *bound);

/* How many triangles of @dst cover each pixel centre of a @width x @height grid, by the
 * same rasterisation as crease_warp_map_new(). Returns (transfer full, g_free). */
guint8 *crease_warp_coverage (const CreaseTopology *topology, const CreaseMesh *dst,
                              int width, int height);

G_END_DECLS
