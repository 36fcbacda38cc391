// SPDX-License-Identifier: GPL-3.0-or-later
/// @file stroke_lanes.h
/// @brief The footprint of one straight stroke segment, cut into lanes.
///
/// A segment from A to B of width w covers the columns whose centres lie at
/// along-distance t in [0, |AB|) and sideways offset s in [-w/2, w/2). Each
/// column belongs to lane floor(s + w/2), and each lane lists its columns in
/// the stroke direction v, which is the order the pencil's tip meets them.
#pragma once

#include <vector>

#include "core/accessibility.h"

namespace pencilvox {

struct LaneColumn {
  int x, y;
  float t;  ///< along-distance from the segment's start, voxels
  float s;  ///< sideways offset from the axis, voxels, in [-width/2, width/2)
};

struct SegmentFootprint {
  float ax, ay, vx, vy, length;      ///< start, unit direction, length
  Rect bounds;                       ///< columns of the sheet it touches
  std::vector<std::vector<LaneColumn>> lanes;
  std::size_t columns = 0;
  std::size_t clipped = 0;           ///< columns of the footprint off the sheet
};

/// Lanes of the segment (ax, ay) -> (bx, by) of width w over an nx x ny sheet.
SegmentFootprint segment_footprint(float ax, float ay, float bx, float by, float width, int nx, int ny);

struct DotColumn {
  int x, y;
  float r;  ///< distance of the column's centre from the dot's centre, voxels
};

/// The round footprint of a tap: the columns whose centres lie within
/// width / 2 of (cx, cy), and always the column under the centre (a dot
/// narrower than a voxel still covers one), in row order.
struct DotFootprint {
  Rect bounds;                       ///< columns of the sheet it touches
  std::vector<DotColumn> columns;    ///< on the sheet
  std::size_t clipped = 0;           ///< columns of the footprint off the sheet
};

DotFootprint dot_footprint(float cx, float cy, float width, int nx, int ny);

}  // namespace pencilvox
