// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/composition.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <vector>

#include <algorithm>
#include <cmath>

namespace pencilvox {

namespace {
struct Sums {
  double pulp = 0, talc = 0;
};
}  // namespace

Composition measure_composition(const Canvas& canvas) {
  Composition c;
  const std::size_t n = canvas.paper_voxel_count();
  // Fixed chunks summed in order keep the figures identical run to run.
  constexpr std::size_t kChunk = 1 << 16;
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  std::vector<Sums> partial(chunks);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, chunks), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t ch = r.begin(); ch < r.end(); ++ch) {
      Sums s;
      const std::size_t end = std::min(n, (ch + 1) * kChunk);
      for (std::size_t v = ch * kChunk; v < end; ++v) {
        float pulp, talc;
        canvas.paper_voxel(v, pulp, talc);
        s.pulp += pulp;
        s.talc += talc;
      }
      partial[ch] = s;
    }
  });
  Sums total;
  for (const auto& s : partial) total.pulp += s.pulp, total.talc += s.talc;
  const double volume = static_cast<double>(n);
  c.pulp_share = total.pulp / volume;
  c.talc_share = total.talc / volume;
  c.air_share = std::max(0.0, 1.0 - c.pulp_share - c.talc_share);

  canvas.for_each_pigment([&](int, int, int, const PigmentVoxel& v) {
    c.pigment_total += v.amount;
    ++c.pigment_voxels;
  });

  const std::size_t columns = static_cast<std::size_t>(canvas.size_x()) * canvas.size_y();
  double sum = 0, sum2 = 0;
  int lo = canvas.size_z(), hi = 0;
  for (std::size_t col = 0; col < columns; ++col) {
    const int h = canvas.height_data()[col];
    sum += h;
    sum2 += double(h) * h;
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  c.height_mean = sum / double(columns);
  c.height_stddev = std::sqrt(std::max(0.0, sum2 / double(columns) - c.height_mean * c.height_mean));
  c.height_min = lo;
  c.height_max = hi;
  return c;
}

}  // namespace pencilvox
