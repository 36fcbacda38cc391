// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/eraser.h"

#include <algorithm>
#include <cmath>

#include "core/accessibility.h"

namespace pencilvox {

float eraser_probe_radius(float softness, float pressure) {
  // A hard eraser bridges the grain like a wide lead (12 voxels); a soft one
  // pressed firmly reaches down into it (2 voxels).
  return 2.f + 10.f * (1.f - softness) * (1.f - 0.6f * pressure);
}

// Up to 4 layers: a soft eraser pressed hard, where a stroke lays a layer or
// two of pigment on the tops (ARCHITECTURE 4.3), takes it all there; a light
// pat of a hard one takes the top voxel at its centre only.
float eraser_layers(float softness, float pressure) { return 4.f * pressure * (0.4f + 0.6f * softness); }

EraserReport apply_eraser(Canvas& canvas, const EraserPats& e, float tolerance) {
  EraserReport report;
  const float angle = e.angle_deg * 3.14159265358979f / 180.f;
  const float ca = std::cos(angle), sa = std::sin(angle);
  const float reach = std::max(e.axis_a, e.axis_b);
  for (const EraserPat& pat : e.pats) {
    ++report.pats;
    const float radius = e.probe_radius > 0.f ? e.probe_radius : eraser_probe_radius(e.softness, pat.pressure);
    const float layers = eraser_layers(e.softness, pat.pressure);
    const Rect box{static_cast<int>(std::floor(pat.x - reach)), static_cast<int>(std::floor(pat.y - reach)),
                   static_cast<int>(std::ceil(pat.x + reach)) + 1, static_cast<int>(std::ceil(pat.y + reach)) + 1};
    // Accessibility as the pat comes down, on the current height field.
    const OdaField oda = compute_oda({canvas.height_data(), canvas.size_x(), canvas.size_y()}, box, radius);
    for (int j = oda.rect.y0; j < oda.rect.y1; ++j)
      for (int i = oda.rect.x0; i < oda.rect.x1; ++i) {
        const float px = i + 0.5f - pat.x, py = j + 0.5f - pat.y;
        const float u = (px * ca + py * sa) / e.axis_a, v = (-px * sa + py * ca) / e.axis_b;
        const float rim = u * u + v * v;
        if (rim >= 1.f) continue;
        ++report.footprint_columns;
        if (oda.at(i, j) >= tolerance) continue;
        const Canvas::PigmentColumn column = canvas.pigment_column(i, j);
        if (!column.amount) continue;
        // The pat presses hardest at its centre and not at all at its rim.
        const int take = static_cast<int>(std::floor(layers * (1.f - rim) + 0.5f));
        if (take <= 0) continue;
        ++report.touched_columns;
        int emptied = 0;
        // From the top of the pigment or of the paper, whichever is higher:
        // bare paper above the pigment shields it.
        for (int k = std::max(column.z_end, canvas.paper_depth()) - 1; k >= 0 && emptied < take; --k) {
          const float amount = canvas.pigment(i, j, k).amount;
          if (amount > 0.f) {
            canvas.set_pigment(i, j, k, PigmentVoxel{});
            report.removed += amount;
            ++emptied;
          } else if (canvas.solid(i, j, k)) {
            break;  // bare paper: what lies under it is out of the eraser's reach
          }
        }
        report.emptied_voxels += static_cast<std::uint64_t>(emptied);
        canvas.update_height(i, j);
      }
  }
  return report;
}

}  // namespace pencilvox
