// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/eraser.h"

#include <algorithm>
#include <cmath>

#include "core/accessibility.h"

namespace pencilvox {

float eraser_probe_radius(const EraserPats& e) {
  if (e.probe_radius > 0.f) return e.probe_radius;
  // A hard eraser bridges the grain like a wide lead (12 voxels); a soft one
  // pressed firmly reaches down into it (2 voxels).
  return 2.f + 10.f * (1.f - e.softness) * (1.f - 0.6f * e.pressure);
}

float eraser_thickness(const EraserPats& e) { return 2.5f * e.pressure * (0.4f + 0.6f * e.softness); }

EraserReport apply_eraser(Canvas& canvas, const EraserPats& e, float tolerance) {
  EraserReport report;
  const float radius = eraser_probe_radius(e);
  const float thickness = eraser_thickness(e);
  const float angle = e.angle_deg * 3.14159265358979f / 180.f;
  const float ca = std::cos(angle), sa = std::sin(angle);
  const float reach = std::max(e.axis_a, e.axis_b);
  for (const auto& [cx, cy] : e.centers) {
    ++report.pats;
    const Rect box{static_cast<int>(std::floor(cx - reach)), static_cast<int>(std::floor(cy - reach)),
                   static_cast<int>(std::ceil(cx + reach)) + 1, static_cast<int>(std::ceil(cy + reach)) + 1};
    // Accessibility as the pat comes down, on the current height field.
    const OdaField oda = compute_oda({canvas.height_data(), canvas.size_x(), canvas.size_y()}, box, radius);
    for (int j = oda.rect.y0; j < oda.rect.y1; ++j)
      for (int i = oda.rect.x0; i < oda.rect.x1; ++i) {
        const float px = i + 0.5f - cx, py = j + 0.5f - cy;
        const float u = (px * ca + py * sa) / e.axis_a, v = (-px * sa + py * ca) / e.axis_b;
        const float rim = u * u + v * v;
        if (rim >= 1.f) continue;
        ++report.footprint_columns;
        if (oda.at(i, j) >= tolerance) continue;
        const Canvas::PigmentColumn column = canvas.pigment_column(i, j);
        if (!column.amount) continue;
        ++report.touched_columns;
        // The pat presses hardest at its centre and fades to nothing at the rim.
        float left = thickness * (1.f - rim);
        for (int k = column.size_z - 1; k >= 0 && left > 0.f; --k) {
          const PigmentVoxel p = canvas.pigment(i, j, k);
          if (p.amount <= 0.f) continue;
          const float take = std::min(p.amount, left);
          const float rest = p.amount - take;
          const float keep = rest / p.amount;  // K and S leave with the amount
          PigmentVoxel kept = p.scaled(keep);
          kept.amount = rest;
          canvas.set_pigment(i, j, k, kept);
          // The ledger counts what the voxel actually lost, so the canvas
          // total falls by exactly `removed`.
          report.removed += double(p.amount) - double(rest);
          left -= take;
        }
        canvas.update_height(i, j);
      }
  }
  return report;
}

}  // namespace pencilvox
