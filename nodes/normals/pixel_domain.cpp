// SPDX-License-Identifier: Apache-2.0
#include "nodes/normals/pixel_domain.h"

#include <cmath>

namespace crease {

std::vector<int> PixelDomain::components(int& count) const {
  std::vector<int> label(pixels_.size(), -1);
  std::vector<int> stack;
  count = 0;
  for (int seed = 0; seed < size(); ++seed) {
    if (label[seed] >= 0) continue;
    label[seed] = count;
    stack.push_back(seed);
    while (!stack.empty()) {
      int k = stack.back();
      stack.pop_back();
      for (int n : {right(k), left(k), up(k), down(k)})
        if (n >= 0 && label[n] < 0) {
          label[n] = count;
          stack.push_back(n);
        }
    }
    ++count;
  }
  return label;
}

PixelDomain PixelDomain::coarsened() const {
  // Floor division by 2: C++20 shifts negative numbers arithmetically.
  const Rect& r = region_;
  const Rect coarse{r.x0 >> 1, r.y0 >> 1, ((r.x1 - 1) >> 1) + 1, ((r.y1 - 1) >> 1) + 1};
  return PixelDomain(coarse, [&](int x, int y) {
    for (int i = 0; i < 4; ++i)
      if (index(2 * x + (i & 1), 2 * y + (i >> 1)) >= 0) return true;
    return false;
  });
}

Prolongation prolongation(const PixelDomain& coarse, int x, int y) {
  const double u = 0.5 * x - 0.25, v = 0.5 * y - 0.25;
  const int x0 = int(std::floor(u)), y0 = int(std::floor(v));
  const double fx = u - x0, fy = v - y0;
  Prolongation p;
  double total = 0;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i)
      if (int k = coarse.index(x0 + i, y0 + j); k >= 0) {
        p.index[p.count] = k;
        p.weight[p.count] = (i ? fx : 1 - fx) * (j ? fy : 1 - fy);
        total += p.weight[p.count++];
      }
  for (int i = 0; i < p.count; ++i) p.weight[i] /= total;
  return p;
}

}  // namespace crease
