// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/fixing.h"

#include <algorithm>

namespace pencilvox {

namespace {

/// Ink-accepting matter (talc and pigment) of a voxel.
float accepting(const Canvas& c, int i, int j, int k) {
  if (!c.contains(i, j)) return 0.f;
  return c.talc(i, j, k) + c.pigment(i, j, k).amount;
}

/// The first voxel a dropped lump reaches: the top solid voxel if it has
/// room, else the one above it.
int drop_level(const Canvas& c, int i, int j) {
  const int h = c.height(i, j);
  if (h == 0) return 0;
  return c.occupancy(i, j, h - 1) < 1.f ? h - 1 : h;
}

/// Falls from above the neighbourhood down to the column's own top and
/// stops at the first level where a side neighbour holds talc or pigment.
int attach_level(const Canvas& c, int i, int j) {
  const int own = drop_level(c, i, j);
  int top = own;
  const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
  for (int n = 0; n < 4; ++n)
    if (c.contains(i + di[n], j + dj[n])) top = std::max(top, c.height(i + di[n], j + dj[n]) - 1);
  for (int k = top; k > own; --k) {
    if (c.occupancy(i, j, k) >= 1.f) continue;
    for (int n = 0; n < 4; ++n)
      if (accepting(c, i + di[n], j + dj[n], k) >= kAttachContact) return k;
  }
  return own;
}

}  // namespace

Deposit deposit(Canvas& canvas, int i, int j, const PigmentVoxel& lump, Fixing fixing) {
  const int rest = fixing == Fixing::Drop ? drop_level(canvas, i, j) : attach_level(canvas, i, j);
  Deposit result{rest, 0.0};
  if (!(lump.amount > 0.f)) return result;
  const float per_amount = 1.f / lump.amount;
  float left = lump.amount;
  for (int k = rest; left > 0.f; ++k) {
    const float free = std::max(0.f, 1.f - canvas.occupancy(i, j, k));
    // The last voxel takes all that is left, so no rounding crumb is dropped.
    const float put = free >= left ? left : free;
    if (put > 0.f) {
      PigmentVoxel part = lump.scaled(put * per_amount);
      part.amount = put;  // exactly, so the amounts placed sum to the lump's
      canvas.add_pigment(i, j, k, part);
    }
    result.placed += put;
    left -= put;
  }
  canvas.update_height(i, j);
  return result;
}

}  // namespace pencilvox
