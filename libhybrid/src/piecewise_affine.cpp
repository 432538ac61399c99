#include "hybrid/piecewise_affine.hpp"

#include <cmath>

#include "hybrid/errors.hpp"

namespace hybrid {

bool LinearConstraint::holds(std::span<const double> x, double slack) const {
  double ax = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) ax += a[i] * x[i];
  switch (kind) {
    case Kind::at_most:
      return ax <= beta + slack;
    case Kind::below:
      return ax < beta;
    case Kind::equal:
      return std::abs(ax - beta) <= slack;
  }
  return false;
}

std::vector<double> Region::unit(int i, double s) const {
  if (i < 0 || i >= dim) {
    throw InvalidArgument("region constraint on component " + std::to_string(i) + " of a " + std::to_string(dim) +
                          "-component state");
  }
  std::vector<double> a(static_cast<std::size_t>(dim), 0.0);
  a[static_cast<std::size_t>(i)] = s;
  return a;
}

Region& Region::and_also(const Region& other) {
  if (other.dim != dim) throw InvalidArgument("regions of different dimensions");
  constraints.insert(constraints.end(), other.constraints.begin(), other.constraints.end());
  return *this;
}

bool Region::contains(std::span<const double> x, double slack) const {
  for (const auto& c : constraints) {
    if (!c.holds(x, slack)) return false;
  }
  return true;
}

QuadraticForm QuadraticForm::zero(int dim) {
  return {Eigen::MatrixXd::Zero(dim, dim), Eigen::VectorXd::Zero(dim), 0.0};
}

double QuadraticForm::operator()(std::span<const double> x) const {
  const Eigen::Map<const Eigen::VectorXd> v(x.data(), static_cast<Eigen::Index>(x.size()));
  return v.dot(H * v) + h.dot(v) + h0;
}

PiecewiseQuadratic on_leading_components(const PiecewiseQuadratic& q, int dim) {
  if (dim < q.dim) throw InvalidArgument("a certificate of more components than the state has");
  PiecewiseQuadratic out{dim, {}};
  for (const auto& p : q.pieces) {
    QuadraticPiece w{p.name, Region(dim), QuadraticForm::zero(dim)};
    w.form.H.topLeftCorner(q.dim, q.dim) = p.form.H;
    w.form.h.head(q.dim) = p.form.h;
    w.form.h0 = p.form.h0;
    for (const auto& c : p.region.constraints) {
      LinearConstraint e = c;
      e.a.resize(static_cast<std::size_t>(dim), 0.0);
      w.region.constraints.push_back(std::move(e));
    }
    out.pieces.push_back(std::move(w));
  }
  return out;
}

}  // namespace hybrid
