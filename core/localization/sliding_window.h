#pragma once

// The localizer's estimator (Sec. II-I): a fixed-length window of camera-frame states in the
// map's frame, joined by IMU preintegration, with the consumer GPS through T_M (map to world)
// behind a chi-square gate, and map point reprojections (Eq. 5) and spline observations (Eq. 6)
// against the fixed map. The oldest state leaves by marginalization (marginalization.h). One
// thread: the window is small, and its result must not depend on the machine.

#include <ceres/loss_function.h>
#include <ceres/manifold.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/common/result.h"
#include "core/estimation/gnss_track.h"
#include "core/estimation/imu_preintegration.h"
#include "core/estimation/marginalization.h"
#include "core/geometry/pinhole_camera.h"
#include "core/geometry/se3.h"
#include "core/io/dataset.h"

namespace semroad {

struct SlidingWindowOptions {
  // States, one per camera frame: 1.4 s at 10 Hz, so a 1 Hz receiver's last fix is still in
  // the window when the next comes and the two chain (MapGnssChainFactor).
  int size = 15;
  // The consumer receiver's error: first-order Gauss-Markov with this time constant (a
  // single-frequency receiver's multipath and atmosphere decorrelate over a minute) under white
  // scatter of this sigma per axis, from fix to fix.
  double gps_tau_s = 60.0;
  double gps_white_sigma_m = 0.3;
  double max_chain_gap_s = 3.0;  // a fix further from the chain's last starts a new chain
  // The gate: a fix whose innovation's squared Mahalanobis distance exceeds this is left out
  // (16.27: 99.9 % of a 3-dof chi-square), with the prediction's own spread added.
  double gps_gate_chi2 = 16.27;
  // T_M's prior: the map is georeferenced by its mapping drive's RTK (centimetres); this
  // leaves room for a map made with a poorer receiver.
  double georeference_sigma_m = 0.1;
  double georeference_sigma_rad = 0.002;
  // Cauchy, on the whitened residual (sigma units). The associations passed their gates, so a
  // few sigma off is the estimate lagging, not an outlier: on town_loop (oracle), scale 3 let
  // the pose trail the map by 0.46 m along the road for seconds, 10 kept it to 0.07 m RMSE, 30
  // let wrong associations in (9 m).
  double visual_loss_scale = 10.0;
  // After the solve, a new spline observation this many sigma off is a wrong association (a lane
  // contour taken for its neighbour): it leaves the window, which is solved again. Map points
  // stay, under the Cauchy loss: their associations passed the Hungarian gate and the ratio
  // test, and dropped as outliers they let a drifting pose drift on (dusk_visit: 1.2 m/s along
  // the road after a stop, every dash corner pointing back refused, 11 m off within 10 s).
  double outlier_sigma = 5.0;
  int max_iterations = 6;
  // The body's sideways and vertical velocity (NonholonomicFactor); 0 leaves it out.
  double nonholonomic_sigma_mps = 0.1;
  std::string Check() const;
};

/// A frame's associations with the map, as the window weighs them.
struct MapPointObservation {
  Eigen::Vector3d p_map = Eigen::Vector3d::Zero();
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double sigma_px = 1.0;
};
struct MapSplineObservation {
  // The control points of the few segments around the association (MapSplineFactor).
  std::vector<Eigen::Vector3d> control;
  double tension = 0.5;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double sigma_px = 0.5;
};
struct FrameObservations {
  std::vector<MapPointObservation> points;
  std::vector<MapSplineObservation> spline_samples;
};

/// The newest state as the window has it after an update.
struct WindowEstimate {
  int64_t t_ns = 0;
  SE3 T_map_cam = SE3::Identity();
  SE3 T_world_map = SE3::Identity();
  Eigen::Matrix<double, 9, 1> motion = Eigen::Matrix<double, 9, 1>::Zero();
};

struct WindowUpdate {
  int gps_used = 0, gps_gated = 0;
  int outliers = 0;  // map observations of the frame dropped after the first solve
  int iterations = 0;
  double seconds = 0.0;  // wall time of the solve and marginalization
};

class SlidingWindow {
 public:
  SlidingWindow(const Dataset& calibration, const SlidingWindowOptions& options = {});
  ~SlidingWindow();

  bool initialized() const { return !states_.empty(); }
  /// Forgets everything (a restart): initialized() is false until the next Reset.
  void Clear();

  /// Forgets everything and starts from one state with a Gaussian prior: the GPS (no map yet)
  /// or a local search's pose. T_M restarts at the identity with the georeference prior.
  void Reset(int64_t t_ns,
             const SE3& T_map_cam,
             const Eigen::Matrix<double, 9, 1>& motion,
             const Eigen::Vector3d& rotation_sigma_rad,
             const Eigen::Vector3d& position_sigma_m,
             const Eigen::Matrix<double, 9, 1>& motion_sigma);

  /// The newest state carried to t_ns by the IMU samples (sorted, covering [newest, t_ns]).
  Result<WindowEstimate> Predict(const std::vector<ImuMeasurement>& imu, int64_t t_ns) const;

  /// Appends the state at t_ns (the frame's), with its IMU factor, the GPS fixes taken since the
  /// newest state (each carried to t_ns by the predicted velocity, gated with the prediction's
  /// spread `prediction_sigma_m` per axis), and the frame's map observations; solves;
  /// marginalizes the oldest state if the window is full.
  Result<WindowUpdate> AddFrame(int64_t t_ns,
                                const std::vector<ImuMeasurement>& imu,
                                const std::vector<EnuFix>& fixes,
                                double prediction_sigma_m,
                                const FrameObservations& observations);

  WindowEstimate Newest() const;
  /// Every state's time and camera pose, oldest first.
  std::vector<std::pair<int64_t, SE3>> Poses() const;
  /// Seconds since the first fix the gate refused without one accepted after it (0 when the
  /// last fix was accepted).
  double GatedSeconds(int64_t t_ns) const;

 private:
  struct State {
    int64_t t_ns = 0;
    double q[4] = {0, 0, 0, 1};  // q_map_cam, Eigen order x y z w
    double p[3] = {0, 0, 0};
    double motion[9] = {0};
  };
  struct Factor {
    std::shared_ptr<ceres::CostFunction> cost;
    bool robust = false;
    std::vector<double*> blocks;
    bool spline = false;  // a spline observation: the one kind the outlier test drops
  };
  struct ChainLink {  // the last accepted fix
    int64_t t_ns = 0;
    Eigen::Vector3d p_world_fix = Eigen::Vector3d::Zero();
    const State* state = nullptr;
  };

  Eigen::Vector3d AntennaInWorld(const State& s) const;
  void AddGps(const EnuFix& fix, State* state, double prediction_sigma_m, WindowUpdate* update);
  void AddNonholonomic(State* s);
  Status Solve(WindowUpdate* update);
  void MarginalizeOldest();

  SlidingWindowOptions options_;
  ImuNoise imu_noise_;
  double gyro_random_walk_ = 0.0, accel_random_walk_ = 0.0;
  SE3 T_cam_imu_ = SE3::Identity();
  Eigen::Matrix3d R_cam_body_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_cam_antenna_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d g_world_ = Eigen::Vector3d::Zero();

  std::deque<std::unique_ptr<State>> states_;
  double q_world_map_[4] = {0, 0, 0, 1};
  double p_world_map_[3] = {0, 0, 0};
  std::vector<Factor> factors_;
  std::vector<std::shared_ptr<MarginalizationPrior>> priors_;
  std::optional<ChainLink> chain_;
  std::optional<int64_t> gated_since_ns_;
  std::unique_ptr<ceres::LossFunction> loss_;
  std::unique_ptr<ceres::Manifold> quaternion_;
  PinholeRadtanCamera camera_;
};

}  // namespace semroad
