#pragma once

#include <ceres/cost_function.h>
#include <ceres/problem.h>

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/catmull_rom.h"

namespace semroad {

/// Sample-consensus initialization and refinement of a lane contour spline (Sec. II-E, Eq. 3).
struct SplineFitOptions {
  // Control point spacing. The paper uses 40 m; on the simulated roads (corner radii 45-80 m)
  // 10 m fits the contours to 1 cm (measured by lane_spline_test and the benchmark).
  double lambda1_m = 10.0;
  double tension = 0.5;
  int max_sequences = 500;                // random control point sequences (the paper: 500)
  int patience = 40;                      // stop after this many sequences without a better one
  double point_sigma_m = 0.1;             // ^x Omega = (0.1 m)^2 I3
  double spacing_sigma_factor = 0.25;     // ^y Omega = (0.25 lambda1)^2
  double direction_radius_factor = 0.25;  // points within this * lambda1 give the end directions
  int score_points = 200;                 // points scored per sequence (a fixed random subset)
  int refine_rounds = 3;                  // association then Ceres solve, this many times
  // The spacing term only keeps the refinement well posed: weaker than in the consensus.
  double refine_spacing_sigma_factor = 1.0;
  int max_refine_iterations = 50;
  uint64_t seed = 1;
  /// Empty when valid, else what is wrong.
  std::string Check() const;
};

struct SplineFitSummary {
  int points = 0;
  int sequences = 0;          // tried by the consensus
  double consensus_cost = 0;  // Eq. 3 of the best sequence, on the scored subset
  int control_points = 0;
  int refine_iterations = 0;  // Ceres iterations over all rounds
  bool converged = false;     // the last Ceres solve ended in convergence
  double rms_residual_m = 0;  // of the inliers (within 3 sigma) after refinement
  double inlier_fraction = 0;
};

/// Picks the best sequence of sample points as C_2 .. C_N+1 and solves the end points C_1 and
/// C_N+2 by the sphere-line intersection of Eq. 3. Empty when the points span less than
/// lambda1 / 2 (no two samples far enough apart). Deterministic in options.seed.
std::optional<CatmullRomSpline> InitializeSpline(const std::vector<Eigen::Vector3d>& points,
                                                 const SplineFitOptions& options,
                                                 SplineFitSummary* summary = nullptr);

/// Refines all control points against all points with Ceres: the point-to-curve residual of
/// each point with its association t as a variable (kept within its segment), a Cauchy loss,
/// and the spacing term of Eq. 3; the association is redone between rounds.
CatmullRomSpline RefineSpline(const CatmullRomSpline& initial,
                              const std::vector<Eigen::Vector3d>& points,
                              const SplineFitOptions& options,
                              SplineFitSummary* summary = nullptr);

/// The point-to-curve residual (P - C(t)) / sigma of one point on segment k with analytic
/// Jacobians: C is linear in the control points (the weights of Eq. 2) and C'(t) gives d/dt.
/// Parameter blocks: C_k-1, C_k, C_k+1, C_k+2 (3 each), then t (1), kept in [k, k+1].
ceres::CostFunction* MakePointToSplineCost(const Eigen::Vector3d& point,
                                           int segment,
                                           double tension,
                                           double sigma_m);

/// The shape terms that keep a spline well posed where few points constrain it: Eq. 3's spacing
/// (|C_k - C_k-1| - lambda1) / spacing_sigma between the on-curve control points, and its end
/// condition |C2 - C1| = |C3 - C2| at both ends (so an end segment cannot curl).
void AddSplineShapePriors(double lambda1_m,
                          double spacing_sigma_m,
                          std::vector<Eigen::Vector3d>* control,
                          ceres::Problem* problem);

/// InitializeSpline then RefineSpline.
std::optional<CatmullRomSpline> FitSpline(const std::vector<Eigen::Vector3d>& points,
                                          const SplineFitOptions& options,
                                          SplineFitSummary* summary = nullptr);

}  // namespace semroad
