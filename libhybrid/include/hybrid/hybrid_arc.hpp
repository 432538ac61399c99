#pragma once
// HybridArc: the samples (t_k, j_k, x_k) of one solution, HyEQ style.
//
// Consecutive samples either flow (t increases, j constant) or jump (t equal,
// j increases by one): a jump is two samples with the same t. The arc stores
// states contiguously (sample k is x[k*dim .. k*dim+dim)) so appending a
// sample never allocates once capacity is reserved.
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hybrid/arc_recording.hpp"
#include "hybrid/hybrid_time.hpp"

namespace hybrid {

// Limits of read_csv, so that a reader of an untrusted file stops early: a
// line longer than max_line_bytes (e.g. /dev/zero, a sparse file: no line
// ends) or more than max_rows samples is refused with the source and the
// limit. The defaults are no limit.
struct CsvReadLimits {
  std::size_t max_line_bytes = std::numeric_limits<std::size_t>::max();
  std::size_t max_rows = std::numeric_limits<std::size_t>::max();
  std::string how_to_raise = {};  // appended to the row refusal: "--max-rows raises it"
};

class HybridArc {
 public:
  HybridArc() = default;
  HybridArc(int dim, std::vector<std::string> component_names);

  int dim() const { return dim_; }
  const std::vector<std::string>& component_names() const { return names_; }
  std::size_t size() const { return t_.size(); }
  bool empty() const { return t_.empty(); }
  void reserve(std::size_t samples);
  // arc_recording.hpp; set before the first push_back. With
  // flow_interval_ends every function below is exact except those that read
  // between the ends of a flow interval (at(), evaluate(), write_csv() see
  // only the kept samples); size() is the kept samples.
  void set_recording(ArcRecording recording, ArcWatch watch = {});
  // How many samples were pushed (size() with every_sample).
  std::size_t recorded_samples() const { return recorded_; }

  void push_back(double t, long j, const double* x);
  template <class Derived>
  void push_back(double t, long j, const Eigen::MatrixBase<Derived>& x) {
    const Eigen::VectorXd copy = x;
    push_back(t, j, copy.data());
  }

  double t(std::size_t k) const { return t_[k]; }
  long j(std::size_t k) const { return j_[k]; }
  std::span<const double> x(std::size_t k) const {
    return {x_.data() + k * static_cast<std::size_t>(dim_), static_cast<std::size_t>(dim_)};
  }
  Eigen::Map<const Eigen::VectorXd> state(std::size_t k) const {
    return Eigen::Map<const Eigen::VectorXd>(x_.data() + k * dim_, dim_);
  }
  const std::vector<double>& times() const { return t_; }
  const std::vector<long>& jump_indices() const { return j_; }
  HybridTime time(std::size_t k) const { return {t_[k], j_[k]}; }
  HybridTime end_time() const { return time(size() - 1); }

  // Sample k -> k+1 is a jump.
  bool is_jump(std::size_t k) const { return j_[k + 1] != j_[k]; }
  long jump_count() const;
  std::vector<double> jump_times() const;
  // Index of the sample just before the n-th jump (n = 0 .. jump_count()-1).
  std::vector<std::size_t> jump_sample_indices() const;
  // The flow intervals [t_j, t_{j+1}] × {j} of the domain, one per j.
  std::vector<FlowInterval> flow_intervals() const;
  // The flow interval of jump index j; throws InvalidArgument if j is not in
  // the domain.
  FlowInterval flow_interval(long j) const;

  // x(t, j), linear interpolation between the samples of flow interval j.
  // Throws InvalidArgument when (t, j) is not in the hybrid time domain.
  Eigen::VectorXd at(double t, long j) const;
  // J(t): the largest j with (t, j) in the domain (the value after all jumps at
  // t). Throws InvalidArgument when t is outside [t_0, T].
  long J(double t) const;

  // f evaluated at every sample: returns one value per sample.
  std::vector<double> evaluate(const std::function<double(std::span<const double>)>& f) const;

  // CSV with header "t,j,<component names>", one row per sample (a jump is
  // two rows with the same t). Full double precision.
  void write_csv(std::ostream& os) const;
  // To a temporary next to `path`, checked, then renamed over it: `path` is
  // never left half-written (a device such as /dev/null is written directly).
  void write_csv(const std::string& path) const;
  // The inverse of write_csv (LF or CRLF line endings); errors name the
  // source, line and column.
  static HybridArc read_csv(std::istream& is, const std::string& source = "csv", const CsvReadLimits& limits = {});
  static HybridArc read_csv(const std::string& path);

 private:
  void append(double t, long j, const double* x);  // one more sample, whatever the recording
  int dim_ = 0;
  std::vector<std::string> names_;
  std::vector<double> t_;
  std::vector<long> j_;
  std::vector<double> x_;
  ArcRecording recording_ = ArcRecording::every_sample;
  ArcWatch watch_;
  bool watched_ = false;   // watch_ of the last sample
  std::size_t fixed_ = 0;  // flow_interval_ends: samples [0, fixed_) are never overwritten
  std::size_t recorded_ = 0;
};

}  // namespace hybrid
