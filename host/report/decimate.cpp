#include "report/decimate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gnc::report {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();
}  // namespace

TimeBins::TimeBins(double t_first, double t_last, std::size_t count)
    : t_first_(t_first), width_((t_last - t_first) / double(std::max<std::size_t>(count, 1))),
      count_(std::max<std::size_t>(count, 1)) {
  if (!(width_ > 0) || !std::isfinite(width_)) width_ = 0;  // one instant: everything in bin 0
}

std::size_t TimeBins::index(double t) const {
  if (width_ == 0) return 0;
  const double k = std::floor((t - t_first_) / width_);
  if (!(k > 0)) return 0;  // also NaN
  return std::min(count_ - 1, std::size_t(k));
}

double TimeBins::centre(std::size_t bin) const { return t_first_ + (double(bin) + 0.5) * width_; }

MinMaxDecimator::MinMaxDecimator(std::size_t signals, TimeBins bins)
    : bins_(bins), pending_(1 + signals), extremes_(signals) {
  out_.values.resize(signals);
}

void MinMaxDecimator::add(double t, const double* values) {
  if (rows_++ == 0) return emit(t, values);
  if (rows_ > 2) bin_row(pending_[0], pending_.data() + 1);
  pending_[0] = t;
  std::copy(values, values + extremes_.size(), pending_.begin() + 1);
}

void MinMaxDecimator::bin_row(double t, const double* values) {
  const std::size_t bin = bins_.index(t);
  if (bin_rows_ > 0 && bin != bin_) flush_bin();
  if (bin_rows_ == 0) {
    bin_ = bin;
    bin_first_t_ = t;
    std::fill(extremes_.begin(), extremes_.end(), Extremes{inf, -inf, 0, 0});
  }
  bin_last_t_ = t;
  for (std::size_t s = 0; s < extremes_.size(); ++s) {
    Extremes& e = extremes_[s];
    if (values[s] < e.min) e.min = values[s], e.min_row = bin_rows_;
    if (values[s] > e.max) e.max = values[s], e.max_row = bin_rows_;  // NaN compares false
  }
  ++bin_rows_;
}

void MinMaxDecimator::flush_bin() {
  if (bin_rows_ == 0) return;
  out_.t.push_back(bin_first_t_);
  if (bin_rows_ > 1) out_.t.push_back(bin_last_t_);
  for (std::size_t s = 0; s < extremes_.size(); ++s) {
    const Extremes& e = extremes_[s];
    std::vector<double>& v = out_.values[s];
    if (e.min > e.max) {  // only NaN in this bin
      v.insert(v.end(), bin_rows_ > 1 ? 2 : 1, nan);
    } else if (bin_rows_ == 1) {
      v.push_back(e.min);
    } else {
      v.push_back(e.min_row <= e.max_row ? e.min : e.max);
      v.push_back(e.min_row <= e.max_row ? e.max : e.min);
    }
  }
  bin_rows_ = 0;
}

void MinMaxDecimator::emit(double t, const double* values) {
  out_.t.push_back(t);
  for (std::size_t s = 0; s < extremes_.size(); ++s) out_.values[s].push_back(values[s]);
}

Decimated MinMaxDecimator::finish() {
  flush_bin();
  if (rows_ >= 2) emit(pending_[0], pending_.data() + 1);
  rows_ = 0;
  return std::move(out_);
}

void StreamQuantile::add(double x) {
  if (std::isnan(x)) return;
  if (count_ < 5) {
    // The first five: kept sorted, exact.
    std::size_t i = count_++;
    for (; i > 0 && height_[i - 1] > x; --i) height_[i] = height_[i - 1];
    height_[i] = x;
    if (count_ == 5)
      for (int k = 0; k < 5; ++k) position_[k] = k + 1;
    return;
  }
  // The cell of x among the markers; the extreme markers follow the extremes.
  int cell;
  if (x < height_[0]) {
    height_[0] = x;
    cell = 0;
  } else if (x >= height_[4]) {
    height_[4] = std::max(height_[4], x);
    cell = 3;
  } else {
    cell = 0;
    while (cell < 3 && x >= height_[cell + 1]) ++cell;
  }
  for (int k = cell + 1; k < 5; ++k) position_[k] += 1;
  ++count_;
  // Where the markers should be now: 1, 1 + (n-1) p/2, 1 + (n-1) p, 1 + (n-1) (1+p)/2, n.
  const double n = double(count_);
  const std::array<double, 5> desired = {1, 1 + (n - 1) * p_ / 2, 1 + (n - 1) * p_,
                                         1 + (n - 1) * (1 + p_) / 2, n};
  for (int k = 1; k < 4; ++k) {
    const double d = desired[k] - position_[k];
    if ((d >= 1 && position_[k + 1] - position_[k] > 1) || (d <= -1 && position_[k - 1] - position_[k] < -1)) {
      const double s = d > 0 ? 1 : -1;
      const double q = height_[k], qp = height_[k + 1], qm = height_[k - 1];
      const double np = position_[k + 1], nk = position_[k], nm = position_[k - 1];
      // The piecewise-parabolic prediction; the linear one where it would leave the neighbours.
      const double parabolic =
          q + s / (np - nm) * ((nk - nm + s) * (qp - q) / (np - nk) + (np - nk - s) * (q - qm) / (nk - nm));
      if (qm < parabolic && parabolic < qp) height_[k] = parabolic;
      else height_[k] = q + s * (s > 0 ? (qp - q) / (np - nk) : (qm - q) / (nm - nk));
      position_[k] += s;
    }
  }
}

double StreamQuantile::value() const {
  if (count_ == 0) return nan;
  if (count_ <= 5) {
    // Linear interpolation between the order statistics, as numpy's default.
    const double rank = p_ * double(count_ - 1);
    const std::size_t below = std::size_t(std::floor(rank));
    const std::size_t above = std::min<std::size_t>(below + 1, count_ - 1);
    return height_[below] + (rank - double(below)) * (height_[above] - height_[below]);
  }
  return height_[2];
}

BandAccumulator::BandAccumulator(std::size_t signals, TimeBins bins)
    : bins_(bins), signals_(signals), sum_of_means_(bins.count() * signals, 0),
      min_(bins.count() * signals, inf), max_(bins.count() * signals, -inf),
      median_(bins.count() * signals, StreamQuantile(0.5)),
      low_(bins.count() * signals, StreamQuantile(band_low_quantile)),
      high_(bins.count() * signals, StreamQuantile(band_high_quantile)),
      runs_(bins.count() * signals, 0), sum_(signals), count_(signals) {}

void BandAccumulator::add(double t, const double* values) {
  const std::size_t bin = bins_.index(t);
  if (in_bin_ && bin != bin_) fold_bin();
  if (!in_bin_) {
    bin_ = bin;
    in_bin_ = true;
    std::fill(sum_.begin(), sum_.end(), 0.0);
    std::fill(count_.begin(), count_.end(), 0);
  }
  for (std::size_t s = 0; s < signals_; ++s) {
    if (std::isnan(values[s])) continue;
    sum_[s] += values[s];
    ++count_[s];
    const std::size_t k = bin_ * signals_ + s;
    min_[k] = std::min(min_[k], values[s]);
    max_[k] = std::max(max_[k], values[s]);
  }
}

void BandAccumulator::fold_bin() {
  for (std::size_t s = 0; s < signals_; ++s) {
    if (count_[s] == 0) continue;
    const std::size_t k = bin_ * signals_ + s;
    const double mean = sum_[s] / count_[s];
    sum_of_means_[k] += mean;
    median_[k].add(mean);
    low_[k].add(mean);
    high_[k].add(mean);
    ++runs_[k];
  }
  in_bin_ = false;
}

void BandAccumulator::end_run() {
  if (in_bin_) fold_bin();
}

Bands BandAccumulator::finish() const {
  Bands out{{}, std::vector<Band>(signals_)};
  for (std::size_t b = 0; b < bins_.count(); ++b) {
    const auto first = runs_.begin() + std::ptrdiff_t(b * signals_);
    if (std::all_of(first, first + std::ptrdiff_t(signals_), [](int runs) { return runs == 0; })) continue;
    out.t.push_back(bins_.centre(b));
    for (std::size_t s = 0; s < signals_; ++s) {
      const std::size_t k = b * signals_ + s;
      const bool any = runs_[k] > 0;
      Band& band = out.signals[s];
      band.mean.push_back(any ? sum_of_means_[k] / runs_[k] : nan);
      band.min.push_back(any ? min_[k] : nan);
      band.max.push_back(any ? max_[k] : nan);
      band.median.push_back(median_[k].value());
      band.low.push_back(low_[k].value());
      band.high.push_back(high_[k].value());
    }
  }
  return out;
}

BinMeans::BinMeans(std::size_t signals, TimeBins bins) : bins_(bins), sum_(signals), count_(signals) {
  out_.values.resize(signals);
}

void BinMeans::add(double t, const double* values) {
  const std::size_t bin = bins_.index(t);
  if (in_bin_ && bin != bin_) flush();
  if (!in_bin_) {
    bin_ = bin;
    in_bin_ = true;
    std::fill(sum_.begin(), sum_.end(), 0.0);
    std::fill(count_.begin(), count_.end(), 0);
  }
  for (std::size_t s = 0; s < sum_.size(); ++s)
    if (!std::isnan(values[s])) sum_[s] += values[s], ++count_[s];
}

void BinMeans::flush() {
  out_.t.push_back(bins_.centre(bin_));
  for (std::size_t s = 0; s < sum_.size(); ++s) out_.values[s].push_back(count_[s] ? sum_[s] / count_[s] : nan);
  in_bin_ = false;
}

Decimated BinMeans::finish() {
  if (in_bin_) flush();
  return std::move(out_);
}

}  // namespace gnc::report
