#include "core/mapping/spline_initialization.h"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

#include "core/common/check.h"
#include "core/geometry/random.h"

namespace semroad {
namespace {

// Points in a 2D grid of cells of the annulus' outer radius: neighbours within it are in the
// 3 x 3 cells around.
class PointGrid {
 public:
  PointGrid(const std::vector<Eigen::Vector3d>& points, double cell_m)
      : points_(points), cell_m_(cell_m) {
    for (size_t i = 0; i < points.size(); ++i)
      cells_[Key(points[i])].push_back(static_cast<int>(i));
  }
  // Indices of points whose distance from `center` lies in [lo, hi].
  void InAnnulus(const Eigen::Vector3d& center, double lo, double hi, std::vector<int>* out) const {
    out->clear();
    const auto [cx, cy] = Key(center);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        const auto it = cells_.find({cx + dx, cy + dy});
        if (it == cells_.end()) continue;
        for (int i : it->second) {
          const double d = (points_[i] - center).norm();
          if (d >= lo && d <= hi) out->push_back(i);
        }
      }
    }
    std::sort(out->begin(), out->end());  // independent of the map's layout
  }

 private:
  std::pair<int, int> Key(const Eigen::Vector3d& p) const {
    return {static_cast<int>(std::floor(p.x() / cell_m_)),
            static_cast<int>(std::floor(p.y() / cell_m_))};
  }
  const std::vector<Eigen::Vector3d>& points_;
  double cell_m_;
  std::map<std::pair<int, int>, std::vector<int>> cells_;
};

// Grows a sequence from a random seed both ways, each step a random sample at a distance in
// [0.5, 1.5] lambda1 that keeps roughly to the direction of travel.
std::vector<Eigen::Vector3d> GrowSequence(const std::vector<Eigen::Vector3d>& points,
                                          const PointGrid& grid,
                                          double lambda,
                                          Random& random) {
  const int seed = random.UniformInt(0, static_cast<int>(points.size()) - 1);
  std::vector<int> candidates;
  grid.InAnnulus(points[seed], 0.5 * lambda, 1.5 * lambda, &candidates);
  if (candidates.empty()) return {};
  const int first = candidates[random.UniformInt(0, static_cast<int>(candidates.size()) - 1)];
  const auto grow = [&](Eigen::Vector3d from, Eigen::Vector3d direction) {
    std::vector<Eigen::Vector3d> out;
    for (int step = 0; step < 10000; ++step) {
      grid.InAnnulus(from, 0.5 * lambda, 1.5 * lambda, &candidates);
      std::vector<int> ahead;
      for (int i : candidates) {
        // Within 30 deg of the current direction: along the lane, never back.
        if ((points[i] - from).normalized().dot(direction) > 0.866) ahead.push_back(i);
      }
      if (ahead.empty()) {
        // Near the end of the lane: a last, shorter step to the farthest sample ahead, so the
        // curve reaches the lane's end instead of stopping up to lambda1 / 2 short of it.
        grid.InAnnulus(from, 0.1 * lambda, 0.5 * lambda, &candidates);
        int farthest = -1;
        for (int i : candidates) {
          if ((points[i] - from).normalized().dot(direction) > 0.866 &&
              (farthest < 0 || (points[i] - from).norm() > (points[farthest] - from).norm())) {
            farthest = i;
          }
        }
        if (farthest >= 0) out.push_back(points[farthest]);
        break;
      }
      const Eigen::Vector3d next =
          points[ahead[random.UniformInt(0, static_cast<int>(ahead.size()) - 1)]];
      direction = (next - from).normalized();
      out.push_back(next);
      from = next;
    }
    return out;
  };
  const Eigen::Vector3d d = (points[first] - points[seed]).normalized();
  std::vector<Eigen::Vector3d> backward = grow(points[seed], -d);
  std::vector<Eigen::Vector3d> sequence(backward.rbegin(), backward.rend());
  sequence.push_back(points[seed]);
  sequence.push_back(points[first]);
  const std::vector<Eigen::Vector3d> forward = grow(points[first], d);
  sequence.insert(sequence.end(), forward.begin(), forward.end());
  return sequence;
}

// The lane direction at `at` from the points around it (principal axis), oriented towards `toward`.
Eigen::Vector3d LocalDirection(const std::vector<Eigen::Vector3d>& points,
                               const Eigen::Vector3d& at,
                               const Eigen::Vector3d& toward,
                               double radius) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<const Eigen::Vector3d*> near;
  for (const auto& p : points) {
    if ((p - at).norm() < radius) near.push_back(&p);
  }
  const Eigen::Vector3d fallback = (toward - at).normalized();
  if (near.size() < 3) return fallback;
  for (const auto* p : near) mean += *p;
  mean /= near.size();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto* p : near) scatter += (*p - mean) * (*p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  Eigen::Vector3d n = eig.eigenvectors().col(2);
  if (n.dot(fallback) < 0) n = -n;
  // A cloud too short to define a direction (a dash's few samples) falls back to the chord.
  return n.dot(fallback) > 0.5 ? n : fallback;
}

// Eq. 3: C1 on the line through C3 along the direction N2 at C2, with |C2 - C1| = |C3 - C2|;
// of the two intersections (C3 itself, and its mirror) the one opposite C3.
Eigen::Vector3d OffCurvePoint(const Eigen::Vector3d& c2,
                              const Eigen::Vector3d& c3,
                              const Eigen::Vector3d& n2) {
  return c3 - 2.0 * n2.dot(c3 - c2) * n2;
}

CatmullRomSpline WithEnds(const std::vector<Eigen::Vector3d>& middle,
                          const std::vector<Eigen::Vector3d>& points,
                          const SplineFitOptions& o) {
  const double radius = o.direction_radius_factor * o.lambda1_m;
  const size_t n = middle.size();
  std::vector<Eigen::Vector3d> control;
  control.push_back(
      OffCurvePoint(middle[0], middle[1], LocalDirection(points, middle[0], middle[1], radius)));
  control.insert(control.end(), middle.begin(), middle.end());
  control.push_back(OffCurvePoint(middle[n - 1], middle[n - 2],
                                  LocalDirection(points, middle[n - 1], middle[n - 2], radius)));
  return CatmullRomSpline(control, o.tension);
}

// Closest point searched near the nearest middle control point only (segments around it).
CurveClosestPoint NearbyClosestPoint(const CatmullRomSpline& s, const Eigen::Vector3d& p) {
  const auto& c = s.control();
  int nearest = 1;
  double best = 1e300;
  for (int i = 1; i + 1 < static_cast<int>(c.size()); ++i) {
    const double d = (c[i] - p).squaredNorm();
    if (d < best) {
      best = d;
      nearest = i;
    }
  }
  // Control point index i is C_{i+1}, shared by segments i and i + 1.
  return s.ClosestPoint(p, nearest, nearest + 1);
}

double Cauchy(double s) { return std::log1p(s); }

double SequenceCost(const CatmullRomSpline& s,
                    const std::vector<Eigen::Vector3d>& scored,
                    const SplineFitOptions& o) {
  double cost = 0.0;
  const double inv_x = 1.0 / (o.point_sigma_m * o.point_sigma_m);
  for (const auto& p : scored) {
    const double d = NearbyClosestPoint(s, p).distance_m;
    cost += Cauchy(d * d * inv_x);
  }
  const double sigma_y = o.spacing_sigma_factor * o.lambda1_m;
  const auto& c = s.control();
  for (size_t k = 2; k + 1 < c.size(); ++k) {  // C_3 .. C_N+1 against their predecessors
    const double r = ((c[k] - c[k - 1]).norm() - o.lambda1_m) / sigma_y;
    cost += r * r;
  }
  return cost;
}

class PointToSplineCost : public ceres::SizedCostFunction<3, 3, 3, 3, 3, 1> {
 public:
  PointToSplineCost(const Eigen::Vector3d& p, int segment, double tension, double sigma)
      : p_(p), segment_(segment), tau_(tension), inv_sigma_(1.0 / sigma) {}

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    const double u = parameters[4][0] - segment_;
    const double u2 = u * u, u3 = u2 * u, tau = tau_;
    // The weights of Eq. 2 and their derivatives in u.
    const double w[4] = {-tau * u3 + 2 * tau * u2 - tau * u, (2 - tau) * u3 + (tau - 3) * u2 + 1,
                         (tau - 2) * u3 + (3 - 2 * tau) * u2 + tau * u, tau * u3 - tau * u2};
    const double dw[4] = {-3 * tau * u2 + 4 * tau * u - tau, 3 * (2 - tau) * u2 + 2 * (tau - 3) * u,
                          3 * (tau - 2) * u2 + 2 * (3 - 2 * tau) * u + tau,
                          3 * tau * u2 - 2 * tau * u};
    Eigen::Vector3d c = Eigen::Vector3d::Zero(), dc = Eigen::Vector3d::Zero();
    for (int i = 0; i < 4; ++i) {
      const Eigen::Map<const Eigen::Vector3d> ci(parameters[i]);
      c += w[i] * ci;
      dc += dw[i] * ci;
    }
    Eigen::Map<Eigen::Vector3d> r(residuals);
    r = (p_ - c) * inv_sigma_;
    if (jacobians) {
      for (int i = 0; i < 4; ++i) {
        if (!jacobians[i]) continue;
        Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J(jacobians[i]);
        J = -w[i] * inv_sigma_ * Eigen::Matrix3d::Identity();
      }
      if (jacobians[4]) {
        Eigen::Map<Eigen::Vector3d> J_t(jacobians[4]);
        J_t = -dc * inv_sigma_;
      }
    }
    return true;
  }

 private:
  Eigen::Vector3d p_;
  int segment_;
  double tau_, inv_sigma_;
};

// Eq. 3's end condition |C2 - C1| = |C3 - C2| kept during refinement, so an end segment with
// few points cannot curl: (|a - b| - |c - b|) / sigma.
struct EqualSpacingResidual {
  explicit EqualSpacingResidual(double sigma) : inv_sigma_(1.0 / sigma) {}
  template <typename T>
  bool operator()(const T* a, const T* b, const T* c, T* residual) const {
    T ab = T(1e-12), cb = T(1e-12);
    for (int i = 0; i < 3; ++i) {
      ab += (a[i] - b[i]) * (a[i] - b[i]);
      cb += (c[i] - b[i]) * (c[i] - b[i]);
    }
    residual[0] = (ceres::sqrt(ab) - ceres::sqrt(cb)) * inv_sigma_;
    return true;
  }
  double inv_sigma_;
};

// The spacing term of Eq. 3: (|C_k - C_k-1| - lambda1) / sigma_y.
struct SpacingResidual {
  SpacingResidual(double lambda, double sigma) : lambda_(lambda), inv_sigma_(1.0 / sigma) {}
  template <typename T>
  bool operator()(const T* a, const T* b, T* residual) const {
    const T dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    residual[0] = (ceres::sqrt(dx * dx + dy * dy + dz * dz + T(1e-12)) - lambda_) * inv_sigma_;
    return true;
  }
  double lambda_, inv_sigma_;
};

}  // namespace

void AddSplineShapePriors(double lambda1_m,
                          double spacing_sigma_m,
                          std::vector<Eigen::Vector3d>* control,
                          ceres::Problem* problem) {
  std::vector<Eigen::Vector3d>& c = *control;
  for (size_t k = 2; k + 1 < c.size(); ++k) {
    problem->AddResidualBlock(new ceres::AutoDiffCostFunction<SpacingResidual, 1, 3, 3>(
                                  new SpacingResidual(lambda1_m, spacing_sigma_m)),
                              nullptr, c[k].data(), c[k - 1].data());
  }
  const size_t n = c.size();
  for (const auto& [off, on, next] :
       {std::tuple<size_t, size_t, size_t>{0, 1, 2}, {n - 1, n - 2, n - 3}}) {
    problem->AddResidualBlock(new ceres::AutoDiffCostFunction<EqualSpacingResidual, 1, 3, 3, 3>(
                                  new EqualSpacingResidual(0.05 * lambda1_m)),
                              nullptr, c[off].data(), c[on].data(), c[next].data());
  }
}

ceres::CostFunction* MakePointToSplineCost(const Eigen::Vector3d& point,
                                           int segment,
                                           double tension,
                                           double sigma_m) {
  return new PointToSplineCost(point, segment, tension, sigma_m);
}

std::string SplineFitOptions::Check() const {
  std::ostringstream s;
  if (!(lambda1_m > 0.5))
    s << "lambda1 must exceed 0.5 m, got " << lambda1_m;
  else if (!(tension > 0 && tension <= 1))
    s << "tension must be in (0, 1], got " << tension;
  else if (max_sequences < 1 || score_points < 10)
    s << "need at least 1 sequence and 10 scored points";
  else if (!(point_sigma_m > 0 && spacing_sigma_factor > 0))
    s << "sigmas must be positive";
  return s.str();
}

std::optional<CatmullRomSpline> InitializeSpline(const std::vector<Eigen::Vector3d>& points,
                                                 const SplineFitOptions& o,
                                                 SplineFitSummary* summary) {
  const std::string problem = o.Check();
  SEMROAD_CHECK(problem.empty()) << problem;
  SplineFitSummary local;
  SplineFitSummary& out = summary ? *summary : local;
  out.points = static_cast<int>(points.size());
  if (points.size() < 2) return std::nullopt;
  Random random(o.seed);
  // One random subset scores every sequence, so costs compare.
  std::vector<Eigen::Vector3d> scored = points;
  if (static_cast<int>(scored.size()) > o.score_points) {
    for (int i = 0; i < o.score_points; ++i) {
      std::swap(scored[i], scored[random.UniformInt(i, static_cast<int>(scored.size()) - 1)]);
    }
    scored.resize(o.score_points);
  }
  const PointGrid grid(points, 1.5 * o.lambda1_m);
  std::optional<CatmullRomSpline> best;
  double best_cost = 1e300;
  int since_best = 0;
  for (out.sequences = 0; out.sequences < o.max_sequences && since_best < o.patience;
       ++out.sequences) {
    const std::vector<Eigen::Vector3d> middle = GrowSequence(points, grid, o.lambda1_m, random);
    ++since_best;
    if (middle.size() < 2) continue;
    const CatmullRomSpline candidate = WithEnds(middle, points, o);
    const double cost = SequenceCost(candidate, scored, o);
    if (cost < best_cost) {
      best_cost = cost;
      best = candidate;
      since_best = 0;
    }
  }
  out.consensus_cost = best ? best_cost : 0.0;
  out.control_points = best ? static_cast<int>(best->control().size()) : 0;
  return best;
}

CatmullRomSpline RefineSpline(const CatmullRomSpline& initial,
                              const std::vector<Eigen::Vector3d>& points,
                              const SplineFitOptions& o,
                              SplineFitSummary* summary) {
  SplineFitSummary local;
  SplineFitSummary& out = summary ? *summary : local;
  CatmullRomSpline spline = initial;
  std::vector<Eigen::Vector3d>& control = spline.mutable_control();
  out.converged = false;
  out.refine_iterations = 0;
  // Associations: solved with the quintic in the first round; later rounds keep Ceres' t unless it
  // ended on its segment's bound, where the closest point may have moved to the next segment.
  std::vector<double> t(points.size(), -1.0);
  std::vector<int> segment(points.size(), 0);
  for (int round = 0; round < o.refine_rounds; ++round) {
    ceres::Problem problem;
    for (size_t j = 0; j < points.size(); ++j) {
      if (round == 0 || t[j] <= segment[j] + 1e-9 || t[j] >= segment[j] + 1.0 - 1e-9) {
        t[j] = NearbyClosestPoint(spline, points[j]).t;
        segment[j] = spline.Segment(t[j]);
      }
      const int k = segment[j];
      problem.AddResidualBlock(
          MakePointToSplineCost(points[j], k, spline.tension(), o.point_sigma_m),
          new ceres::CauchyLoss(1.0), control[k - 2].data(), control[k - 1].data(),
          control[k].data(), control[k + 1].data(), &t[j]);
      problem.SetParameterLowerBound(&t[j], 0, k);
      problem.SetParameterUpperBound(&t[j], 0, k + 1.0);
    }
    AddSplineShapePriors(o.lambda1_m, o.refine_spacing_sigma_factor * o.lambda1_m, &control,
                         &problem);
    ceres::Solver::Options solver;
    // Eliminate the associations t (each touches one segment), then solve for the control points.
    solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (double& tj : t) ordering->AddElementToGroup(&tj, 0);
    for (Eigen::Vector3d& c : control) {
      if (problem.HasParameterBlock(c.data())) ordering->AddElementToGroup(c.data(), 1);
    }
    solver.linear_solver_ordering = ordering;
    // Early rounds only need to get the associations right; the last one converges.
    solver.max_num_iterations = round + 1 < o.refine_rounds ? 10 : o.max_refine_iterations;
    solver.num_threads = 1;
    solver.logging_type = ceres::SILENT;
    ceres::Solver::Summary s;
    ceres::Solve(solver, &problem, &s);
    out.refine_iterations += static_cast<int>(s.iterations.size());
    if (round + 1 == o.refine_rounds) out.converged = s.termination_type == ceres::CONVERGENCE;
  }
  double sum2 = 0.0;
  int inliers = 0;
  for (size_t j = 0; j < points.size(); ++j) {
    const double d = (spline.Position(t[j]) - points[j]).norm();  // at the optimized association
    if (d < 3.0 * o.point_sigma_m) {
      sum2 += d * d;
      ++inliers;
    }
  }
  out.rms_residual_m = inliers ? std::sqrt(sum2 / inliers) : 0.0;
  out.inlier_fraction = points.empty() ? 0.0 : static_cast<double>(inliers) / points.size();
  return spline;
}

std::optional<CatmullRomSpline> FitSpline(const std::vector<Eigen::Vector3d>& points,
                                          const SplineFitOptions& o,
                                          SplineFitSummary* summary) {
  std::optional<CatmullRomSpline> initial = InitializeSpline(points, o, summary);
  if (!initial) return std::nullopt;
  return RefineSpline(*initial, points, o, summary);
}

}  // namespace semroad
