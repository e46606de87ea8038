#pragma once
// A quasi-Newton search for a few expensive responses of a few parameters
// (the calibration's shape factors): Broyden's "good" rank-one update of the
// Jacobian from each new run (C. G. Broyden 1965, Math. Comp. 19, 577-593),
// started from a Jacobian of measured sensitivities. One run per step, and
// every run's cross-effects (a tensile strength that also moves Poisson's
// ratio) are learned, where one secant per parameter would take them as
// noise.
#include <bdem/core/error.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace bdem {

class BroydenSearch {
public:
  // `prior`: d response_i / d parameter_j at the start (square). Its
  // diagonal gives the known direction of each parameter on its own
  // response, which an update never reverses.
  explicit BroydenSearch(Eigen::MatrixXd prior) : prior_(prior), J_(std::move(prior)) {
    require(J_.rows() == J_.cols() && J_.rows() > 0, "BroydenSearch prior rows", double(J_.rows()),
            "must be square and not empty");
    for (Eigen::Index i = 0; i < J_.rows(); ++i)
      require(prior_(i, i) != 0, "BroydenSearch prior diagonal", 0.0, "must be non-zero");
  }

  // The responses y measured at parameters x. From the second call on, the
  // Jacobian takes the secant of the last two points (where x moved).
  void observe(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
    require(x.size() == J_.cols() && y.size() == J_.rows(), "BroydenSearch observe size", double(x.size()),
            "must match the prior");
    if (seen_) {
      const Eigen::VectorXd dx = x - x_, dy = y - y_;
      const double dd = dx.squaredNorm();
      if (dd > 0) J_ += (dy - J_ * dx) * dx.transpose() / dd;
      // Noise can flip or null a diagonal term: keep the prior's there.
      for (Eigen::Index i = 0; i < J_.rows(); ++i)
        if (J_(i, i) * prior_(i, i) < 0.1 * prior_(i, i) * prior_(i, i)) J_(i, i) = prior_(i, i);
    }
    x_ = x;
    y_ = y;
    seen_ = true;
  }

  // The Newton step from the last point towards `target`, shortened as a
  // whole (its direction kept) so that no component exceeds max_step.
  Eigen::VectorXd step(const Eigen::VectorXd& target, const Eigen::VectorXd& max_step) const {
    require(seen_, "BroydenSearch step", 0.0, "needs a point observed first");
    Eigen::VectorXd s = J_.fullPivLu().solve(target - y_);
    if (!s.allFinite()) s = (target - y_).cwiseQuotient(prior_.diagonal());  // singular: one by one
    double scale = 1;
    for (Eigen::Index i = 0; i < s.size(); ++i)
      if (std::abs(s(i)) > max_step(i)) scale = std::min(scale, max_step(i) / std::abs(s(i)));
    return scale * s;
  }

  const Eigen::MatrixXd& jacobian() const { return J_; }

private:
  Eigen::MatrixXd prior_, J_;
  Eigen::VectorXd x_, y_;
  bool seen_ = false;
};

}  // namespace bdem
