// The empirical distribution a compare's report draws for a metric over one variant's runs.
#pragma once

#include <cstddef>
#include <vector>

namespace gnc::report {

// A staircase: at x[i] the curve rises to p[i] (x sorted, p non-decreasing).
struct Cdf {
  std::vector<double> x, p;
};

// The CDF of `values` (the metric of the runs that have one: NaN and infinities are left out)
// as a fraction of all `runs`: p is the share of every run whose value is <= x, so a variant
// with failed runs tops out below 1, at the share that has a value. Of n values at most
// `max_steps` steps are kept, at evenly spaced ranks with the largest included (10^5 runs stay a
// few kilobytes): the curve is then the true one at those ranks.
Cdf empirical_cdf(std::vector<double> values, std::size_t runs, std::size_t max_steps = 400);

}  // namespace gnc::report
