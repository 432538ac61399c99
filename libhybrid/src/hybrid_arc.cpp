#include "hybrid/hybrid_arc.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "hybrid/errors.hpp"

namespace hybrid {

HybridArc::HybridArc(int dim, std::vector<std::string> component_names)
    : dim_(dim), names_(std::move(component_names)) {
  if (dim <= 0) throw InvalidArgument("HybridArc: dimension must be positive, got " + std::to_string(dim));
  if (names_.empty()) {
    for (int i = 0; i < dim; ++i) names_.push_back("x" + std::to_string(i + 1));
  }
  if (static_cast<int>(names_.size()) != dim) {
    throw InvalidArgument("HybridArc: " + std::to_string(names_.size()) + " component names for dimension " +
                          std::to_string(dim));
  }
}

void HybridArc::reserve(std::size_t samples) {
  t_.reserve(samples);
  j_.reserve(samples);
  x_.reserve(samples * static_cast<std::size_t>(dim_));
}

void HybridArc::set_recording(ArcRecording recording, ArcWatch watch) {
  recording_ = recording;
  watch_ = std::move(watch);
}

void HybridArc::push_back(double t, long j, const double* x) {
  ++recorded_;
  if (recording_ == ArcRecording::flow_interval_ends) {
    if (empty()) {
      // The first sample is kept whatever the watch says, and stored before
      // the watch is asked: the watch is the model's code (its |x|_A), and
      // a throw there must still leave x0 in the arc (model_error keeps
      // every sample stored before the throw; an empty arc has no end).
      append(t, j, x);
      fixed_ = size();
      watched_ = watch_ && watch_({x, static_cast<std::size_t>(dim_)});
      return;
    }
    const bool watched = watch_ && watch_({x, static_cast<std::size_t>(dim_)});
    const bool changed = watched != watched_;
    watched_ = watched;
    // The latest sample of a flow interval replaces the previous latest,
    // unless that one is fixed: the interval's first, a jump's pre-jump
    // sample, either side of a change of the watch.
    if (j == j_.back() && !changed && size() > fixed_) {
      t_.back() = t;
      std::copy(x, x + dim_, x_.end() - dim_);
      return;
    }
    const bool fix = j != j_.back() || changed;
    append(t, j, x);
    if (fix) fixed_ = size();
    return;
  }
  append(t, j, x);
}

void HybridArc::append(double t, long j, const double* x) {
  t_.push_back(t);
  j_.push_back(j);
  x_.insert(x_.end(), x, x + dim_);
}

long HybridArc::jump_count() const {
  if (empty()) return 0;
  return j_.back() - j_.front();
}

std::vector<std::size_t> HybridArc::jump_sample_indices() const {
  std::vector<std::size_t> idx;
  for (std::size_t k = 0; k + 1 < size(); ++k) {
    if (is_jump(k)) idx.push_back(k);
  }
  return idx;
}

std::vector<double> HybridArc::jump_times() const {
  std::vector<double> times;
  for (std::size_t k : jump_sample_indices()) times.push_back(t_[k]);
  return times;
}

std::vector<FlowInterval> HybridArc::flow_intervals() const {
  std::vector<FlowInterval> out;
  if (empty()) return out;
  FlowInterval current{j_[0], t_[0], t_[0]};
  for (std::size_t k = 1; k < size(); ++k) {
    if (j_[k] != current.j) {
      out.push_back(current);
      current = FlowInterval{j_[k], t_[k], t_[k]};
    } else {
      current.t_end = t_[k];
    }
  }
  out.push_back(current);
  return out;
}

FlowInterval HybridArc::flow_interval(long j) const {
  if (empty() || j < j_.front() || j > j_.back()) {
    throw InvalidArgument("HybridArc::flow_interval: j = " + std::to_string(j) + " is not in the hybrid time domain");
  }
  for (const FlowInterval& iv : flow_intervals()) {
    if (iv.j == j) return iv;
  }
  throw InvalidArgument("HybridArc::flow_interval: j = " + std::to_string(j) + " not found");
}

Eigen::VectorXd HybridArc::at(double t, long j) const {
  // Samples of one j are contiguous and sorted by t: binary search inside them.
  const auto first = std::lower_bound(j_.begin(), j_.end(), j);
  const auto last = std::upper_bound(j_.begin(), j_.end(), j);
  if (first == last) {
    throw InvalidArgument("HybridArc::at: j = " + std::to_string(j) + " is not in the domain");
  }
  const std::size_t lo = static_cast<std::size_t>(first - j_.begin());
  const std::size_t hi = static_cast<std::size_t>(last - j_.begin()) - 1;
  if (t < t_[lo] || t > t_[hi]) {
    std::ostringstream os;
    os << "HybridArc::at: t = " << t << " is outside the flow interval [" << t_[lo] << ", " << t_[hi]
       << "] of j = " << j;
    throw InvalidArgument(os.str());
  }
  const auto it = std::lower_bound(t_.begin() + static_cast<long>(lo), t_.begin() + static_cast<long>(hi) + 1, t);
  std::size_t k = static_cast<std::size_t>(it - t_.begin());
  if (t_[k] == t) return state(k);
  const std::size_t k0 = k - 1;
  const double w = (t - t_[k0]) / (t_[k] - t_[k0]);
  return (1.0 - w) * state(k0) + w * state(k);
}

long HybridArc::J(double t) const {
  if (empty() || t < t_.front() || t > t_.back()) {
    throw InvalidArgument("HybridArc::J: t is outside the arc's time span");
  }
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  return j_[static_cast<std::size_t>(it - t_.begin()) - 1];
}

std::vector<double> HybridArc::evaluate(const std::function<double(std::span<const double>)>& f) const {
  std::vector<double> out;
  out.reserve(size());
  for (std::size_t k = 0; k < size(); ++k) out.push_back(f(x(k)));
  return out;
}

void HybridArc::write_csv(std::ostream& os) const {
  os << "t,j";
  for (const auto& n : names_) os << ',' << n;
  os << '\n';
  os.precision(std::numeric_limits<double>::max_digits10);
  for (std::size_t k = 0; k < size(); ++k) {
    os << t_[k] << ',' << j_[k];
    for (double v : x(k)) os << ',' << v;
    os << '\n';
  }
}

void HybridArc::write_csv(const std::string& path) const {
  // Never half-written: a temporary next to the file, checked after it is
  // flushed and closed (a full disk often shows only then), then renamed
  // over it. (hybridsim's own outputs also fsync: apps/hybridsim/atomic_output.hpp.)
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) {
    std::ofstream device(path);  // /dev/null, a FIFO: nothing to rename over
    write_csv(device);
    device.close();
    if (!device) throw InvalidArgument("error while writing '" + path + "'");
    return;
  }
  static std::atomic<unsigned long> counter{0};
  const std::string tmp = path + ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(counter.fetch_add(1));
  std::ofstream out(tmp);
  if (!out) throw InvalidArgument("cannot open output file '" + path + "' for writing");
  write_csv(out);
  out.close();
  if (!out) {
    std::filesystem::remove(tmp, ec);
    throw InvalidArgument("error while writing '" + path + "'");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InvalidArgument("cannot replace '" + path + "': " + ec.message());
  }
}

namespace {

// std::getline, but refusing a line past `max` bytes before reading it all
// (/dev/zero or a sparse file has no line end: getline would grow without
// bound). False at the end of the input with nothing read, as getline.
bool bounded_getline(std::istream& is, std::string& line, std::size_t max, const std::string& source, long row) {
  line.clear();
  std::streambuf* buf = is.rdbuf();
  for (;;) {
    const int c = buf->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      is.setstate(std::ios::eofbit);
      return !line.empty();
    }
    if (c == '\n') return true;
    if (line.size() >= max) {
      throw InvalidArgument(source + ":" + std::to_string(row) + ": a line longer than " + std::to_string(max) +
                            " bytes (not a solution CSV?)");
    }
    line.push_back(static_cast<char>(c));
  }
}

}  // namespace

HybridArc HybridArc::read_csv(std::istream& is, const std::string& source, const CsvReadLimits& limits) {
  std::string line;
  long line_number = 0;
  // Windows line endings too: a line's trailing '\r' is not part of its last cell.
  auto next_line = [&] {
    if (!bounded_getline(is, line, limits.max_line_bytes, source, ++line_number)) return false;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  if (!next_line()) throw InvalidArgument(source + ": empty file (expected a header t,j,...)");
  auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::stringstream ss(l);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    return out;
  };
  auto header = split(line);
  if (header.size() < 3 || header[0] != "t" || header[1] != "j") {
    throw InvalidArgument(source + ":1: header must be t,j,<components>, got '" + line + "'");
  }
  HybridArc arc(static_cast<int>(header.size() - 2), std::vector<std::string>(header.begin() + 2, header.end()));
  std::vector<double> x(arc.dim());
  for (long row = 2; next_line(); ++row) {
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != header.size()) {
      throw InvalidArgument(source + ":" + std::to_string(row) + ": " + std::to_string(cells.size()) +
                            " values, the header has " + std::to_string(header.size()));
    }
    auto number = [&](const std::string& c, std::size_t col) {
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      if (c.empty() || end != c.c_str() + c.size()) {
        throw InvalidArgument(source + ":" + std::to_string(row) + ": column " + header[col] + ": '" + c +
                              "' is not a number");
      }
      return v;
    };
    if (arc.size() >= limits.max_rows) {
      throw InvalidArgument(source + ":" + std::to_string(row) + ": more than " + std::to_string(limits.max_rows) +
                            " samples (the row limit" +
                            (limits.how_to_raise.empty() ? "" : "; " + limits.how_to_raise) + ")");
    }
    const double t = number(cells[0], 0);
    const double j = number(cells[1], 1);
    for (int i = 0; i < arc.dim(); ++i) x[i] = number(cells[i + 2], i + 2);
    arc.push_back(t, static_cast<long>(j), x.data());
  }
  if (arc.empty()) throw InvalidArgument(source + ": no samples");
  return arc;
}

HybridArc HybridArc::read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidArgument("cannot open '" + path + "' for reading");
  return read_csv(in, path);
}

}  // namespace hybrid
