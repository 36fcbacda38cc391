// SPDX-License-Identifier: GPL-3.0-or-later
/// @file fixing.h
/// @brief The two fixing operators of paper figure 8, from surface-growth
/// models: how a lump of pigment comes to rest.
///
/// - drop (random deposition): the lump falls straight down its column and
///   settles on top of whatever material is there;
/// - attach (ballistic deposition): the lump falls down its column and
///   sticks at first contact with the top or the side of talc or pigment in
///   a neighbouring column, which leaves overhangs and pores.
/// A lump fills the free space (1 - occupancy) of the voxel where it rests and
/// what does not fit goes to the voxels above, so occupancy stays <= 1 and
/// nothing is lost: the canvas grows in z when a deposit reaches its top.
#pragma once

#include "core/canvas.h"
#include "core/optics.h"

namespace pencilvox {

enum class Fixing { Drop, Attach };

/// Occupancy of talc or pigment at which a neighbour catches a falling lump.
inline constexpr float kAttachContact = 0.25f;

struct Deposit {
  int rest_z = 0;       ///< voxel where the lump came to rest
  double placed = 0.0;  ///< pigment added to the canvas (the amount, up to float rounding)
};

/// Deposits the lump (its amount with all its extensive channels) in column
/// (i, j), which must be on the sheet, and updates the column's height. Each
/// voxel it fills takes the lump's channels in proportion to the amount it takes.
Deposit deposit(Canvas& canvas, int i, int j, const PigmentVoxel& lump, Fixing fixing);

}  // namespace pencilvox
