#include "core/estimation/factors/spline_observation_factor.h"

#include <ceres/numeric_diff_cost_function.h>
#include <gtest/gtest.h>

#include "core/geometry/random.h"
#include "core/geometry/se3.h"
#include "core/mapping/spline_initialization.h"
#include "tests/test_camera.h"

namespace semroad {
namespace {

PinholeRadtanCamera Camera() { return testing::TestCamera640x400(); }

// Evaluates a cost function's residuals and Jacobians at the given parameter blocks.
void Evaluate(const ceres::CostFunction& f,
              const std::vector<double*>& blocks,
              Eigen::VectorXd* r,
              std::vector<Eigen::MatrixXd>* J) {
  r->resize(f.num_residuals());
  std::vector<std::vector<double>> storage;
  std::vector<double*> jacobians;
  for (int size : f.parameter_block_sizes()) storage.emplace_back(f.num_residuals() * size);
  for (auto& s : storage) jacobians.push_back(s.data());
  ASSERT_TRUE(f.Evaluate(blocks.data(), r->data(), jacobians.data()));
  J->clear();
  for (size_t b = 0; b < storage.size(); ++b) {
    J->push_back(Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        storage[b].data(), f.num_residuals(), f.parameter_block_sizes()[b]));
  }
}

// A camera 1.5 m above a lane curve's segment 2 ahead of it (camera frame: z forward, y down),
// and an association t on that segment.
struct CameraOverCurve {
  Eigen::Quaterniond q;
  Eigen::Vector3d p;
  std::vector<Eigen::Vector3d> c;
  double t;
};
CameraOverCurve RandomCameraOverCurve(Random& random) {
  CameraOverCurve s;
  s.q = Eigen::Quaterniond(
      ExpSO3(Eigen::Vector3d(random.Gaussian(0.05), random.Gaussian(0.05), random.Gaussian(0.05))));
  s.p = Eigen::Vector3d(random.Gaussian(0.5), random.Gaussian(0.5), random.Gaussian(0.5));
  for (int i = 0; i < 4; ++i)
    s.c.emplace_back(random.Gaussian(2.0) + 1.0, 1.5 + random.Gaussian(0.1), 8.0 + 6.0 * i);
  s.t = 2.0 + random.Uniform(0.05, 0.95);
  return s;
}

TEST(SplineObservationFactor, JacobiansMatchNumericDifferentiation) {
  Random random(3);
  const PinholeRadtanCamera camera = Camera();
  for (int trial = 0; trial < 20; ++trial) {
    auto [q, p, c, t] = RandomCameraOverCurve(random);
    const Eigen::Vector2d pixel(random.Uniform(100, 500), random.Uniform(200, 380));
    const SplineObservationFactor functor(pixel, 0.52, 2, 0.5, camera);
    std::unique_ptr<ceres::CostFunction> autodiff(
        SplineObservationFactor::Create(pixel, 0.52, 2, 0.5, camera));
    ceres::NumericDiffOptions numeric_options;
    numeric_options.relative_step_size = 1e-7;
    ceres::NumericDiffCostFunction<SplineObservationFactor, ceres::CENTRAL, 2, 4, 3, 3, 3, 3, 3, 1>
        numeric(new SplineObservationFactor(pixel, 0.52, 2, 0.5, camera), ceres::TAKE_OWNERSHIP, 2,
                numeric_options);
    const std::vector<double*> blocks = {q.coeffs().data(), p.data(),    c[0].data(), c[1].data(),
                                         c[2].data(),       c[3].data(), &t};
    Eigen::VectorXd ra, rn;
    std::vector<Eigen::MatrixXd> Ja, Jn;
    Evaluate(*autodiff, blocks, &ra, &Ja);
    Evaluate(numeric, blocks, &rn, &Jn);
    EXPECT_LT((ra - rn).norm(), 1e-9);
    for (size_t b = 0; b < Ja.size(); ++b) {
      // Central differences: ~1e-6 relative accuracy on these magnitudes (up to ~1e3 px/m).
      EXPECT_LT((Ja[b] - Jn[b]).norm(), 1e-5 * (1.0 + Ja[b].norm())) << "block " << b << "\n"
                                                                     << Ja[b] << "\n"
                                                                     << Jn[b];
    }
    // The residual is zero at the pixel the curve point projects to.
    const Eigen::Vector3d on_curve =
        CatmullRomPoint(c[0].data(), c[1].data(), c[2].data(), c[3].data(), t - 2.0, 0.5);
    const Eigen::Vector2d projected = *camera.Project(q.conjugate() * (on_curve - p));
    const SplineObservationFactor exact(projected, 0.52, 2, 0.5, camera);
    double r[2];
    ASSERT_TRUE(exact(q.coeffs().data(), p.data(), c[0].data(), c[1].data(), c[2].data(),
                      c[3].data(), &t, r));
    EXPECT_LT(std::hypot(r[0], r[1]), 1e-9);
  }
}

TEST(SplineCoplanarFactor, JacobiansMatchNumericDifferentiationAndVanishOnThePlane) {
  Random random(5);
  for (int trial = 0; trial < 20; ++trial) {
    auto [q, p, c, t] = RandomCameraOverCurve(random);
    Eigen::Vector4d plane;
    plane << Eigen::Vector3d(random.Gaussian(0.05), -1.0, random.Gaussian(0.05)).normalized(),
        1.5 + random.Gaussian(0.1);
    std::unique_ptr<ceres::CostFunction> autodiff(SplineCoplanarFactor::Create(2, 0.5, 0.4));
    ceres::NumericDiffOptions numeric_options;
    numeric_options.relative_step_size = 1e-7;
    ceres::NumericDiffCostFunction<SplineCoplanarFactor, ceres::CENTRAL, 1, 4, 4, 3, 3, 3, 3, 3, 1>
        numeric(new SplineCoplanarFactor(2, 0.5, 0.4), ceres::TAKE_OWNERSHIP, 1, numeric_options);
    const std::vector<double*> blocks = {plane.data(), q.coeffs().data(), p.data(),    c[0].data(),
                                         c[1].data(),  c[2].data(),       c[3].data(), &t};
    Eigen::VectorXd ra, rn;
    std::vector<Eigen::MatrixXd> Ja, Jn;
    Evaluate(*autodiff, blocks, &ra, &Ja);
    Evaluate(numeric, blocks, &rn, &Jn);
    EXPECT_LT((ra - rn).norm(), 1e-9);
    for (size_t b = 0; b < Ja.size(); ++b)
      EXPECT_LT((Ja[b] - Jn[b]).norm(), 1e-6 * (1.0 + Ja[b].norm())) << "block " << b;
    // Zero when the plane passes through the curve point (in the camera frame).
    const Eigen::Vector3d on_curve_cam =
        q.conjugate() *
        (CatmullRomPoint(c[0].data(), c[1].data(), c[2].data(), c[3].data(), t - 2.0, 0.5) - p);
    plane[3] = -plane.head<3>().dot(on_curve_cam);
    Evaluate(*autodiff, blocks, &ra, &Ja);
    EXPECT_LT(std::abs(ra[0]), 1e-12);
  }
}

TEST(PointToSplineCost, AnalyticJacobiansMatchNumericDifferentiation) {
  Random random(4);
  struct Functor {
    Eigen::Vector3d point;
    bool operator()(const double* c0,
                    const double* c1,
                    const double* c2,
                    const double* c3,
                    const double* t,
                    double* r) const {
      const Eigen::Vector3d q = CatmullRomPoint(c0, c1, c2, c3, t[0] - 2.0, 0.5);
      for (int i = 0; i < 3; ++i) r[i] = (point[i] - q[i]) / 0.1;
      return true;
    }
  };
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Eigen::Vector3d> c;
    for (int i = 0; i < 4; ++i)
      c.emplace_back(10.0 * i + random.Gaussian(1), random.Gaussian(1), random.Gaussian(0.2));
    double t = 2.0 + random.Uniform(0, 1);
    const Eigen::Vector3d point(random.Gaussian(10) + 15, random.Gaussian(2), random.Gaussian(1));
    std::unique_ptr<ceres::CostFunction> analytic(MakePointToSplineCost(point, 2, 0.5, 0.1));
    ceres::NumericDiffCostFunction<Functor, ceres::CENTRAL, 3, 3, 3, 3, 3, 1> numeric(
        new Functor{point});
    const std::vector<double*> blocks = {c[0].data(), c[1].data(), c[2].data(), c[3].data(), &t};
    Eigen::VectorXd ra, rn;
    std::vector<Eigen::MatrixXd> Ja, Jn;
    Evaluate(*analytic, blocks, &ra, &Ja);
    Evaluate(numeric, blocks, &rn, &Jn);
    EXPECT_LT((ra - rn).norm(), 1e-12);
    for (size_t b = 0; b < Ja.size(); ++b)
      EXPECT_LT((Ja[b] - Jn[b]).norm(), 1e-6 * (1.0 + Ja[b].norm())) << "block " << b;
  }
}

}  // namespace
}  // namespace semroad
