// SPDX-License-Identifier: GPL-3.0-or-later
/// @file paper.h
/// @brief The paper microstructure sub-model (paper 3.3, ARCHITECTURE 4.1).
///
/// Pulp fibers are rods: cylinders whose radius narrows at random
/// (constriction), with stretches where one face is cut away (defacing), a
/// gentle sideways wander and a few thin fibrils (fringes). They share the
/// machine direction with a random local spread and ignore each other, so
/// their densities add up into a net of varying density. Talc disks are added
/// with (L - P) U P: talc only fills what pulp leaves free. The sheet wraps
/// around at its edges (primitives crossing an edge come in on the other
/// side), so the counts hold exactly and the texture is uniform to the edges.
///
/// Scan conversion is analytic per column: the rod's chord at the column
/// centre gives a z-interval whose overlap with each layer is the voxel's
/// partial coverage. Work is split into stripes of columns and each stripe
/// takes its primitives in index order, so the sums (and the voxels) are the
/// same whatever the number of threads.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/canvas.h"
#include "core/paper_params.h"
#include "core/progress.h"

namespace pencilvox {

struct PaperStats {
  std::int64_t fibers = 0, fibrils = 0, disks = 0;
};

/// Canvas shape for these parameters (paper depth plus headroom).
CanvasShape paper_shape(const PaperParams& params);

/// Fills an empty canvas of paper_shape(params) with paper and rebuilds its
/// height field. Throws Cancelled when the sink asks to stop.
PaperStats generate_paper(Canvas& canvas, const PaperParams& params, std::uint64_t seed,
                          ProgressSink& progress = null_progress());

/// Bytes generate_paper needs beside the canvas, at most: the survey of
/// every fiber, the fibers of one band with their placements, the disks and
/// a stripe's scratch per thread.
std::size_t paper_generator_bytes(const PaperParams& params, int threads);

/// Nominal shares of pulp and talc by the primitives' own volumes
/// (pi r^2 L per fiber, pi R^2 t per disk): the terms of Table 1's volume(%).
struct PrimitiveShares {
  double pulp_volume = 0, talc_volume = 0;
  double pulp_share() const { return pulp_volume / (pulp_volume + talc_volume); }
  double talc_share() const { return talc_volume / (pulp_volume + talc_volume); }
};
PrimitiveShares primitive_shares(const PaperParams& params);

/// Volumes (voxels) of the pulp primitives (fibers and their fibrils) and of
/// the talc disks as generated: constricted, defaced and fringed, each
/// primitive whole however much it overlaps others or leaves the sheet's
/// layers, before the clamp and (L - P) U P. Their shares are our reading of
/// Table 1's volume(%) (ARCHITECTURE 4.1).
struct GeneratedVolumes {
  double pulp = 0, talc = 0;
  double pulp_share() const { return pulp / (pulp + talc); }
  double talc_share() const { return talc / (pulp + talc); }
};
/// Makes the primitives of generate_paper(params, seed) again, without
/// voxels, and integrates their volumes: fast (no scan conversion).
GeneratedVolumes measure_primitive_volumes(const PaperParams& params, std::uint64_t seed);
/// The same volumes by scan conversion: the primitives drawn with density 1,
/// unclamped, into a scratch volume deep enough to hold them whole, and
/// summed. Costs a paper generation and more memory; tests hold
/// measure_primitive_volumes against it.
GeneratedVolumes draw_primitive_volumes(const PaperParams& params, std::uint64_t seed,
                                        ProgressSink& progress = null_progress());

}  // namespace pencilvox
