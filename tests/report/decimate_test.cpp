#include "report/decimate.hpp"

#include <algorithm>
#include <cmath>
#include <doctest/doctest.h>
#include <limits>

using namespace gnc::report;

namespace {
constexpr double missing = std::numeric_limits<double>::quiet_NaN();

Decimated decimate(const std::vector<double>& t, const std::vector<double>& v, std::size_t bins) {
  MinMaxDecimator d(1, TimeBins(t.front(), t.back(), bins));
  for (std::size_t i = 0; i < t.size(); ++i) d.add(t[i], &v[i]);
  return d.finish();
}
}  // namespace

TEST_CASE("report: decimation keeps every bin's min and max and both endpoints") {
  // 100 000 rows (1 kHz for 100 s) into 1000 bins of 100 rows: about 2000 points.
  const std::size_t rows = 100000, bins = 1000;
  std::vector<double> t(rows), v(rows);
  for (std::size_t i = 0; i < rows; ++i) t[i] = double(i) * 1e-3, v[i] = std::sin(t[i]);
  v.front() = 0.25;  // endpoints that are no bin's extreme
  v.back() = -0.5;
  v[54321] = 5;      // a one-sample spike and dip that plain subsampling would lose
  v[777] = -3;
  const Decimated d = decimate(t, v, bins);

  CHECK(d.t.size() <= 2 * bins + 2);
  CHECK(d.t.front() == t.front());
  CHECK(d.values[0].front() == 0.25);
  CHECK(d.t.back() == t.back());
  CHECK(d.values[0].back() == -0.5);
  CHECK(*std::max_element(d.values[0].begin(), d.values[0].end()) == 5);
  CHECK(*std::min_element(d.values[0].begin(), d.values[0].end()) == -3);
  CHECK(std::is_sorted(d.t.begin(), d.t.end()));
  CHECK(std::adjacent_find(d.t.begin(), d.t.end()) == d.t.end());  // strictly increasing

  // Every bin's extremes are in the output, among the points inside that bin's time span.
  const TimeBins tb(t.front(), t.back(), bins);
  for (std::size_t b = 0; b < bins; b += 97) {
    double lo = INFINITY, hi = -INFINITY, out_lo = INFINITY, out_hi = -INFINITY;
    for (std::size_t i = 1; i + 1 < rows; ++i)
      if (tb.index(t[i]) == b) lo = std::min(lo, v[i]), hi = std::max(hi, v[i]);
    for (std::size_t p = 1; p + 1 < d.t.size(); ++p)
      if (tb.index(d.t[p]) == b) out_lo = std::min(out_lo, d.values[0][p]), out_hi = std::max(out_hi, d.values[0][p]);
    CHECK(out_lo == lo);
    CHECK(out_hi == hi);
  }
}

TEST_CASE("report: decimation places the earlier extreme first") {
  // One bin of a falling then rising signal: min comes after max in time.
  const std::vector<double> t = {0, 1, 2, 3, 4, 5}, v = {0, 9, 1, -7, 2, 0};
  const Decimated d = decimate(t, v, 1);
  CHECK(d.t == std::vector<double>{0, 1, 4, 5});
  CHECK(d.values[0] == std::vector<double>{0, 9, -7, 0});
}

TEST_CASE("report: a log shorter than the bin count comes out unchanged") {
  std::vector<double> t(50), v(50);
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = 0.01 * double(i), v[i] = double(i * i);
  const Decimated d = decimate(t, v, 1000);
  CHECK(d.t == t);
  CHECK(d.values[0] == v);
}

TEST_CASE("report: NaN samples are skipped and an all-NaN bin is a gap") {
  const std::vector<double> t = {0, 1, 2, 3, 4, 5, 6, 7, 8}, v = {0, 1, missing, 2, missing, missing, 3, 1, 0};
  const Decimated d = decimate(t, v, 4);  // bins of 2 s: [1], [2 3], [4 5], [6 7]
  REQUIRE(d.values[0].size() == d.t.size());
  CHECK(d.values[0][1] == 1);
  CHECK(d.values[0][2] == 2);  // the NaN at t = 2 is skipped, the bin's one number stays
  CHECK(std::isnan(d.values[0][4]));
  CHECK(std::isnan(d.values[0][5]));
}

TEST_CASE("report: a Monte Carlo band is the mean over runs with the min and max of any run") {
  // Three runs, constant 1, 2 and 6; the third ends at t = 5 of 10.
  BandAccumulator band(1, TimeBins(0, 10, 10));
  for (const double value : {1.0, 2.0, 6.0}) {
    const double end = value == 6 ? 5 : 10;
    for (double t = 0; t <= end; t += 0.25) band.add(t, &value);
    band.end_run();
  }
  const std::vector<Band> b = band.finish().signals;
  CHECK(band.finish().t.front() == doctest::Approx(0.5));  // bin centres
  CHECK(b[0].mean[0] == doctest::Approx(3));
  CHECK(b[0].min[0] == 1);
  CHECK(b[0].max[0] == 6);
  CHECK(b[0].mean[7] == doctest::Approx(1.5));  // only the two runs still flying
  CHECK(b[0].max[7] == 2);
  // Median and percentiles 10 and 90 of {1, 2, 6}, interpolated between order statistics.
  CHECK(b[0].median[0] == 2);
  CHECK(b[0].low[0] == doctest::Approx(1.2));   // rank 0.2: 1 + 0.2 (2 - 1)
  CHECK(b[0].high[0] == doctest::Approx(5.2));  // rank 1.8: 2 + 0.8 (6 - 2)
  CHECK(b[0].median[7] == doctest::Approx(1.5));
}

TEST_CASE("report: a stream quantile is exact up to five values and close after, in constant memory") {
  StreamQuantile median(0.5), p10(0.1), p90(0.9);
  CHECK(std::isnan(median.value()));
  for (const double v : {5.0, 1.0, 3.0}) median.add(v);
  CHECK(median.value() == 3);
  // 10^4 values spread evenly over [0, 1) in a scrambled order (a fixed multiplicative hash):
  // the estimates land within 0.01 of the true quantiles (the P2 paper reports errors of this
  // order for smooth distributions).
  StreamQuantile m(0.5);
  for (uint64_t i = 0; i < 10000; ++i) {
    const double v = double((i * 7919) % 10000) / 10000.0;
    m.add(v);
    p10.add(v);
    p90.add(v);
  }
  CHECK(std::fabs(m.value() - 0.5) < 0.01);
  CHECK(std::fabs(p10.value() - 0.1) < 0.01);
  CHECK(std::fabs(p90.value() - 0.9) < 0.01);
}

TEST_CASE("report: a band over fewer rows than bins leaves out the empty bins") {
  // 30 rows over 100 bins: 70 bins hold nothing and would cut the curve into dots.
  BandAccumulator band(1, TimeBins(0, 2.9, 100));
  for (int i = 0; i < 30; ++i) {
    const double t = 0.1 * i, value = i;
    band.add(t, &value);
  }
  band.end_run();
  const Bands b = band.finish();
  CHECK(b.t.size() == 30);
  CHECK(b.signals[0].mean.size() == 30);
  CHECK(std::none_of(b.signals[0].mean.begin(), b.signals[0].mean.end(), [](double v) { return std::isnan(v); }));
}
