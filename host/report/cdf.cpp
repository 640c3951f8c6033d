#include "report/cdf.hpp"

#include <algorithm>
#include <cmath>

namespace gnc::report {

Cdf empirical_cdf(std::vector<double> values, std::size_t runs, std::size_t max_steps) {
  std::erase_if(values, [](double v) { return !std::isfinite(v); });
  Cdf cdf;
  const std::size_t n = values.size();
  if (n == 0 || runs == 0 || max_steps == 0) return cdf;
  std::sort(values.begin(), values.end());
  const std::size_t steps = std::min(n, max_steps);
  for (std::size_t k = 1; k <= steps; ++k) {
    const std::size_t rank = (k * n + steps - 1) / steps;  // ceil(k n / steps): ranks 1..n, the last n
    // Equal values are one step, at the highest rank among them.
    if (!cdf.x.empty() && values[rank - 1] == cdf.x.back()) {
      cdf.p.back() = double(rank) / double(runs);
      continue;
    }
    cdf.x.push_back(values[rank - 1]);
    cdf.p.push_back(double(rank) / double(runs));
  }
  return cdf;
}

}  // namespace gnc::report
