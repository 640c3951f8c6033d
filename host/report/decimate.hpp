// Decimation for display: curves of any length become about 2 points per time bin, so a chart
// stays fast however long the run. Never used for metrics.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gnc::report {

// `count` equal time bins over [t_first, t_last].
class TimeBins {
 public:
  TimeBins(double t_first, double t_last, std::size_t count);
  std::size_t count() const { return count_; }
  std::size_t index(double t) const;  // clamped to the first and last bin
  double centre(std::size_t bin) const;

 private:
  double t_first_, width_;
  std::size_t count_;
};

// One run's curves, decimated: values[signal][point] at times t[point].
struct Decimated {
  std::vector<double> t;
  std::vector<std::vector<double>> values;
};

// Keeps the first and the last row as they are and, for every bin in between and every signal,
// its smallest and largest value in the order they occurred, placed at the times of the bin's
// first and last rows. Peaks survive, every time is a real sample time shared by all signals,
// and a log shorter than the bin count comes out unchanged. NaN samples are skipped; a bin
// with no number gives NaN (a gap).
class MinMaxDecimator {
 public:
  MinMaxDecimator(std::size_t signals, TimeBins bins);
  void add(double t, const double* values);  // rows in time order
  Decimated finish();

 private:
  struct Extremes {
    double min, max;
    std::size_t min_row, max_row;
  };
  void bin_row(double t, const double* values);
  void flush_bin();
  void emit(double t, const double* values);

  TimeBins bins_;
  Decimated out_;
  std::size_t rows_ = 0;
  std::vector<double> pending_;  // the latest row (time first): the last row is kept exactly
  std::size_t bin_ = 0, bin_rows_ = 0;
  double bin_first_t_ = 0, bin_last_t_ = 0;
  std::vector<Extremes> extremes_;
};

// One quantile of a stream of numbers in constant memory: the P-square algorithm (Jain and
// Chlamtac, "The P2 algorithm for dynamic calculation of quantiles and histograms without
// storing observations", CACM 28(10), 1985). Exact up to five values, an estimate after that
// (its five markers follow the stream); deterministic. For display only.
class StreamQuantile {
 public:
  explicit StreamQuantile(double p) : p_(p) {}
  void add(double x);
  double value() const;  // NaN before the first value

 private:
  double p_;
  uint32_t count_ = 0;
  std::array<double, 5> height_{};   // marker heights
  std::array<double, 5> position_{};  // marker positions, 1-based
};

// A group of runs (Monte Carlo): per bin and signal, over the runs (each run counted by its
// average in the bin): the mean, the median and the 10th and 90th percentiles, and the
// smallest and largest value any run had in it.
struct Band {
  std::vector<double> mean, min, max;  // NaN where no run has a number
  std::vector<double> median, low, high;  // low, high: percentiles 10 and 90 (StreamQuantile)
};
inline constexpr double band_low_quantile = 0.1, band_high_quantile = 0.9;
struct Bands {
  std::vector<double> t;     // the centres of the bins some run reached
  std::vector<Band> signals;
};

// Memory: per bin and signal a few numbers, whatever the number of runs (10^5 runs fit).
class BandAccumulator {
 public:
  BandAccumulator(std::size_t signals, TimeBins bins);
  void add(double t, const double* values);  // one run's rows in time order
  void end_run();
  // Bins that no run reached are left out: with fewer rows than bins they would break
  // every curve into dots.
  Bands finish() const;

 private:
  void fold_bin();

  TimeBins bins_;
  std::size_t signals_;
  std::vector<double> sum_of_means_, min_, max_;  // [bin * signals + signal]
  std::vector<StreamQuantile> median_, low_, high_;
  std::vector<int> runs_;
  // The current run's current bin.
  std::size_t bin_ = 0;
  bool in_bin_ = false;
  std::vector<double> sum_;
  std::vector<int> count_;
};

// One run as a thin trace: its average per bin, at the centres of the bins it reached (NaN
// where a signal had no number in a bin).
class BinMeans {
 public:
  BinMeans(std::size_t signals, TimeBins bins);
  void add(double t, const double* values);  // rows in time order
  Decimated finish();

 private:
  void flush();
  TimeBins bins_;
  Decimated out_;
  std::size_t bin_ = 0;
  bool in_bin_ = false;
  std::vector<double> sum_;
  std::vector<int> count_;
};

}  // namespace gnc::report
