#include "core/mapping/semantic_landmarks.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <tuple>

#include "core/common/check.h"
#include "core/common/parallel_for.h"
#include "core/estimation/batch_solve.h"
#include "core/estimation/factors/point_factors.h"
#include "core/estimation/manifolds.h"
#include "core/geometry/mesh.h"

namespace semroad {
namespace {

Eigen::Vector3d BearingOf(const PinholeRadtanCamera& camera, const Eigen::Vector2d& pixel) {
  const Eigen::Vector3d ray = camera.Unproject(pixel);
  return ray / ray.z();
}

// The reprojection of a world point into a fixed camera, for refining a triangulated point.
struct FixedCameraReprojection {
  SE3 T_cam_world;
  Eigen::Vector2d pixel;
  double sqrt_info;
  const PinholeRadtanCamera* camera;
  template <typename T>
  bool operator()(const T* p_world, T* residual) const {
    const Eigen::Matrix<T, 3, 1> p_cam =
        T_cam_world.linear().cast<T>() * Eigen::Map<const Eigen::Matrix<T, 3, 1>>(p_world) +
        T_cam_world.translation().cast<T>();
    return ReprojectionResidual(*camera, p_cam, pixel, sqrt_info, residual);
  }
};

// A point refined by its reprojections, and its largest standard deviation (metres) with the
// keyframe poses taken as known.
struct RefinedPoint {
  Eigen::Vector3d p_world;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double max_sigma_m = std::numeric_limits<double>::infinity();
};

// The rays' least-squares point weighs far observations most (their pixel noise spans the most
// metres); the point that best reprojects weighs them as the pixels do. Its covariance is what
// tells a point seen from nearly one direction (a far pole driven towards) from a fixed one.
RefinedPoint RefineByReprojection(const std::vector<KeyframeState>& keyframes,
                                  const PinholeRadtanCamera& camera,
                                  const std::vector<KeypointObservation>& observations,
                                  const Eigen::Vector3d& start) {
  RefinedPoint refined{start};
  Eigen::Vector3d& X = refined.p_world;
  ceres::Problem problem;
  for (const KeypointObservation& o : observations) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<FixedCameraReprojection, 2, 3>(new FixedCameraReprojection{
            Inverse(keyframes[o.keyframe].T_world_cam()), o.pixel, 1.0 / o.sigma_px, &camera}),
        nullptr, X.data());
  }
  ceres::Solver::Options options;
  options.max_num_iterations = 10;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    X = start;
    return refined;
  }
  ceres::Covariance::Options covariance_options;
  covariance_options.algorithm_type = ceres::DENSE_SVD;  // 3 x 3, and honest when near singular
  covariance_options.null_space_rank = -1;
  ceres::Covariance covariance(covariance_options);
  const std::vector<std::pair<const double*, const double*>> blocks = {{X.data(), X.data()}};
  Eigen::Matrix3d& cov = refined.covariance;
  if (covariance.Compute(blocks, &problem) &&
      covariance.GetCovarianceBlock(X.data(), X.data(), cov.data())) {
    const double largest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues()(2);
    refined.max_sigma_m = std::sqrt(std::max(largest, 0.0));
  }
  return refined;
}

}  // namespace

Eigen::Vector3d SemanticLandmark::PointInWorld(const std::vector<KeyframeState>& keyframes) const {
  SEMROAD_CHECK(anchor >= 0) << "landmark not triangulated";
  return keyframes[anchor].T_world_cam() * PointInAnchor(point.data());
}

bool SemanticLandmark::OnGround() const { return IsGroundClass(semantic_class); }

std::vector<SemanticLandmark> CollectLandmarks(const std::vector<FrameDetections>& keyframes) {
  std::map<std::pair<int, int>, SemanticLandmark> by_key;
  const auto add = [&](int track, int index, SemanticClass c, int keyframe,
                       const KeypointDetection& k) {
    if (track < 0) return;
    SemanticLandmark& l = by_key[{track, index}];
    l.track_id = track;
    l.index = index;
    l.semantic_class = c;
    l.observations.push_back({keyframe, k.pixel, k.sigma_px});
  };
  for (size_t f = 0; f < keyframes.size(); ++f) {
    const int keyframe = static_cast<int>(f);
    for (const ObjectDetection& o : keyframes[f].objects) {
      for (const KeypointDetection& k : o.keypoints)
        add(o.track_id, k.index, o.semantic_class, keyframe, k);
    }
    for (const LaneCornerPair& pair : keyframes[f].corner_pairs) {
      if (pair.track_id < 0) continue;  // untracked
      for (const KeypointDetection& k : pair.corners) {
        add(pair.track_id, k.index, SemanticClass::kLaneDashed, keyframe, k);
        by_key[{pair.track_id, k.index}].far_end = !pair.NearEnd();
      }
    }
  }
  std::vector<SemanticLandmark> out;
  for (auto& [key, l] : by_key) out.push_back(std::move(l));
  return out;
}

std::vector<ObjectCorner> CornersInObjects(const TrackedFrame& frame,
                                           const cv::Mat& gray,
                                           PointDescriber* describer) {
  std::vector<ObjectCorner> out;
  std::vector<Eigen::Vector2d> pixels;
  for (const TrackedPoint& p : frame.points) {
    const ObjectDetection* owner = nullptr;
    double owner_area = std::numeric_limits<double>::infinity();
    for (const ObjectDetection& o : frame.detections.objects) {
      if (o.track_id < 0 || !IsPoleClass(o.semantic_class)) continue;
      const double area = (o.box[2] - o.box[0]) * (o.box[3] - o.box[1]);
      if (p.pixel.x() >= o.box[0] && p.pixel.x() <= o.box[2] && p.pixel.y() >= o.box[1] &&
          p.pixel.y() <= o.box[3] && area < owner_area) {
        owner = &o;
        owner_area = area;
      }
    }
    if (owner == nullptr) continue;
    out.push_back({p.track_id, owner->track_id, owner->semantic_class, p.pixel, std::nullopt});
    pixels.push_back(p.pixel);
  }
  const std::vector<std::optional<BriskDescriptor>> descriptors = describer->Describe(gray, pixels);
  for (size_t i = 0; i < out.size(); ++i) out[i].descriptor = descriptors[i];
  return out;
}

std::vector<SemanticLandmark> CollectClassicalLandmarks(
    const std::vector<std::vector<ObjectCorner>>& keyframes, double sigma_px) {
  // Per corner track, the keyframes of each object box it was seen in.
  std::map<int, std::map<int, std::vector<std::pair<int, const ObjectCorner*>>>> by_corner;
  for (size_t k = 0; k < keyframes.size(); ++k) {
    for (const ObjectCorner& c : keyframes[k])
      by_corner[c.corner_id][c.object_track].emplace_back(static_cast<int>(k), &c);
  }
  std::vector<SemanticLandmark> out;
  for (const auto& [corner, by_object] : by_corner) {
    const auto owner = std::max_element(
        by_object.begin(), by_object.end(),
        [](const auto& a, const auto& b) { return a.second.size() < b.second.size(); });
    SemanticLandmark l;
    l.track_id = owner->first;
    l.index = kClassicalPointIndex;
    l.corner_id = corner;
    l.semantic_class = owner->second.front().second->semantic_class;
    std::vector<BriskDescriptor> described;
    for (const auto& [keyframe, c] : owner->second) {
      l.observations.push_back({keyframe, c->pixel, sigma_px});
      if (c->descriptor) described.push_back(*c->descriptor);
    }
    // A few, spread over the track, vote as well as all: the views change slowly.
    constexpr size_t kMaxDescriptors = 5;
    const size_t n = std::min(described.size(), kMaxDescriptors);
    for (size_t i = 0; i < n; ++i)
      l.descriptors.push_back(described[n == 1 ? 0 : i * (described.size() - 1) / (n - 1)]);
    out.push_back(std::move(l));
  }
  return out;
}

std::string TriangulationOptions::Check() const {
  if (min_observations < 2) return "min_observations must be >= 2";
  if (min_ground_observations < 2) return "min_ground_observations must be >= 2";
  if (!(min_parallax_deg > 0.0)) return "min_parallax_deg must be > 0";
  if (!(max_depth_m > 0.0)) return "max_depth_m must be > 0";
  if (!(max_reprojection_px > 0.0)) return "max_reprojection_px must be > 0";
  if (!(classical_max_reprojection_px > 0.0)) return "classical_max_reprojection_px must be > 0";
  if (!(max_sigma_m > 0.0)) return "max_sigma_m must be > 0";
  return "";
}

std::optional<Eigen::Vector3d> TriangulateRays(const std::vector<SE3>& T_world_cam,
                                               const std::vector<Eigen::Vector3d>& bearings,
                                               double min_parallax_rad) {
  SEMROAD_CHECK(T_world_cam.size() == bearings.size()) << "one bearing per camera";
  // Minimizes the sum of squared distances to the rays: sum (I - d d^T) (X - c) = 0.
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> directions;
  for (size_t i = 0; i < bearings.size(); ++i) {
    const Eigen::Vector3d d = (T_world_cam[i].linear() * bearings[i]).normalized();
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - d * d.transpose();
    A += P;
    b += P * T_world_cam[i].translation();
    directions.push_back(d);
  }
  double parallax = 0.0;
  for (size_t i = 0; i < directions.size(); ++i) {
    for (size_t j = i + 1; j < directions.size(); ++j)
      parallax =
          std::max(parallax, std::acos(std::clamp(directions[i].dot(directions[j]), -1.0, 1.0)));
  }
  if (parallax < min_parallax_rad) return std::nullopt;
  return A.ldlt().solve(b);
}

int TriangulateLandmarks(const std::vector<KeyframeState>& keyframes,
                         const PinholeRadtanCamera& camera,
                         const TriangulationOptions& options,
                         std::vector<SemanticLandmark>* landmarks,
                         int threads) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  ParallelFor(static_cast<int>(landmarks->size()), threads, [&](int index) {
    SemanticLandmark& l = (*landmarks)[index];
    l.triangulated = false;
    const int min_observations = IsGroundClass(l.semantic_class) ? options.min_ground_observations
                                                                 : options.min_observations;
    if (static_cast<int>(l.observations.size()) < min_observations) return;
    // Triangulate, drop the observations that disagree (beyond max_reprojection_px or 3 sigma),
    // and again from the rest.
    std::optional<Eigen::Vector3d> X;
    for (int round = 0; round < 2 && static_cast<int>(l.observations.size()) >= min_observations;
         ++round) {
      std::vector<SE3> poses;
      std::vector<Eigen::Vector3d> bearings;
      for (const KeypointObservation& o : l.observations) {
        poses.push_back(keyframes[o.keyframe].T_world_cam());
        bearings.push_back(BearingOf(camera, o.pixel));
      }
      X = TriangulateRays(poses, bearings, options.min_parallax_deg * M_PI / 180.0);
      if (!X) break;
      std::vector<KeypointObservation> kept;
      for (size_t i = 0; i < poses.size(); ++i) {
        const Eigen::Vector3d p_cam = Inverse(poses[i]) * *X;
        const auto pixel = camera.Project(p_cam);
        const double gate =
            l.Classical()
                ? std::min(options.classical_max_reprojection_px, 3.0 * l.observations[i].sigma_px)
                : std::max(options.max_reprojection_px, 3.0 * l.observations[i].sigma_px);
        if (p_cam.z() > 0.0 && pixel && (*pixel - l.observations[i].pixel).norm() <= gate)
          kept.push_back(l.observations[i]);
      }
      const bool all_kept = kept.size() == l.observations.size();
      l.observations = std::move(kept);
      if (all_kept) break;
      X.reset();
    }
    if (!X || static_cast<int>(l.observations.size()) < min_observations) return;
    const RefinedPoint refined = RefineByReprojection(keyframes, camera, l.observations, *X);
    if (!(refined.max_sigma_m <= options.max_sigma_m)) return;
    X = refined.p_world;
    l.covariance = refined.covariance;
    // The anchor is the keyframe nearest the point, where a pixel's noise moves it least.
    int anchor = -1;
    double depth = std::numeric_limits<double>::infinity();
    for (const KeypointObservation& o : l.observations) {
      const double z = (Inverse(keyframes[o.keyframe].T_world_cam()) * *X).z();
      if (z < depth) {
        depth = z;
        anchor = o.keyframe;
      }
    }
    if (depth > options.max_depth_m) return;
    const Eigen::Vector3d p_anchor = Inverse(keyframes[anchor].T_world_cam()) * *X;
    l.anchor = anchor;
    l.point = Eigen::Vector3d(p_anchor.x() / p_anchor.z(), p_anchor.y() / p_anchor.z(),
                              1.0 / p_anchor.z());
    l.triangulated = true;
  });
  return static_cast<int>(std::count_if(landmarks->begin(), landmarks->end(),
                                        [](const SemanticLandmark& l) { return l.triangulated; }));
}

std::string SemanticBundleOptions::Check() const {
  if (!(cauchy_scale > 0.0)) return "cauchy_scale must be > 0";
  if (!(point_cauchy_scale > 0.0)) return "point_cauchy_scale must be > 0";
  if (!(coplanar_sigma_m > 0.0)) return "coplanar_sigma_m must be > 0";
  if (!(coplanar_range_m > 0.0)) return "coplanar_range_m must be > 0";
  if (!(vertical_reject_m > 0.0)) return "vertical_reject_m must be > 0";
  if (!(panel_facing_sigma_deg >= 0.0 && panel_facing_sigma_deg < 90.0))
    return "panel_facing_sigma_deg must be in [0, 90)";
  if (!(panel_facing_max_m > 0.0)) return "panel_facing_max_m must be > 0";
  if (!(upright_sigma_m >= 0.0)) return "upright_sigma_m must be >= 0";
  if (!(road_contact_sigma_m >= 0.0)) return "road_contact_sigma_m must be >= 0";
  if (!(level_across_sigma_deg >= 0.0)) return "level_across_sigma_deg must be >= 0";
  if (const std::string l = lane_factors.Check(); !l.empty()) return "lane_factors: " + l;
  if (max_iterations < 1) return "max_iterations must be >= 1";
  if (threads < 1) return "threads must be >= 1";
  if (const std::string g = gnss_inertial.Check(); !g.empty()) return "gnss_inertial: " + g;
  return "";
}

namespace {

Eigen::Vector2d HorizontalMean(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p.head<2>();
  return mean / static_cast<double>(points.size());
}

// The vertical plane (phi, e) through `through` along the horizontal `direction`.
Eigen::Vector2d VerticalPlaneAlong(const Eigen::Vector2d& through,
                                   const Eigen::Vector2d& direction) {
  const Eigen::Vector2d normal(-direction.y(), direction.x());
  return {std::atan2(normal.y(), normal.x()), -normal.dot(through)};
}

// The camera's x axis (across the road it drives) in the keyframe nearest `p` from above, if one
// lies within `max_m`.
std::optional<Eigen::Vector2d> AcrossTheRoadNear(const std::vector<KeyframeState>& keyframes,
                                                 const Eigen::Vector2d& p,
                                                 double max_m) {
  const KeyframeState* nearest = nullptr;
  double nearest_m2 = max_m * max_m;
  for (const KeyframeState& k : keyframes) {
    const double m2 = (k.p_world_cam.head<2>() - p).squaredNorm();
    if (m2 <= nearest_m2) std::tie(nearest, nearest_m2) = std::make_pair(&k, m2);
  }
  if (nearest == nullptr) return std::nullopt;
  return (nearest->q_world_cam * Eigen::Vector3d::UnitX()).head<2>().normalized();
}

}  // namespace

Eigen::Vector2d FitVerticalPlane(const std::vector<Eigen::Vector3d>& points,
                                 const Eigen::Vector3d& camera_x_world) {
  const Eigen::Vector2d mean = HorizontalMean(points);
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector3d& p : points)
    scatter += (p.head<2>() - mean) * (p.head<2>() - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  constexpr double kMinSpreadM2 = 0.1 * 0.1;
  return VerticalPlaneAlong(mean, eig.eigenvalues()[1] > kMinSpreadM2
                                      ? Eigen::Vector2d(eig.eigenvectors().col(1))
                                      : Eigen::Vector2d(camera_x_world.head<2>().normalized()));
}

// The distance from `p` to a pole object as its deep points draw it (sim/world/keypoints.h):
// the skeleton from the base to the top to the head or panel centre (indices 0-2), and the
// outline it carries (indices 3 on: a sign's panel, a traffic light's face).
double DistanceToObject(const std::map<int, Eigen::Vector3d>& deep, const Eigen::Vector3d& p) {
  std::vector<Eigen::Vector3d> skeleton, outline;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [index, q] : deep) {
    (index <= 2 ? skeleton : outline).push_back(q);
    best = std::min(best, (p - q).norm());
  }
  for (size_t i = 0; i + 1 < skeleton.size(); ++i)
    best = std::min(best, DistanceToSegment(p, skeleton[i], skeleton[i + 1]));
  for (size_t i = 1; i + 1 < outline.size(); ++i)
    best = std::min(best, DistanceToTriangle(p, outline[0], outline[i], outline[i + 1]));
  return best;
}

int DropClassicalOffObjects(const std::vector<KeyframeState>& keyframes,
                            double max_plane_distance_m,
                            double max_outside_m,
                            std::vector<SemanticLandmark>* landmarks) {
  struct Object {
    std::map<int, Eigen::Vector3d> deep;  // by keypoint index
    Eigen::Vector2d phi_e = Eigen::Vector2d::Zero();
    int anchor = 0;
  };
  std::map<int, Object> objects;
  for (const SemanticLandmark& l : *landmarks) {
    if (!l.triangulated || l.Classical() || !IsPoleClass(l.semantic_class)) continue;
    Object& o = objects[l.track_id];
    o.deep[l.index] = l.PointInWorld(keyframes);
    o.anchor = l.anchor;
  }
  for (auto& [track, o] : objects) {
    if (o.deep.size() < 2) continue;
    std::vector<Eigen::Vector3d> points;
    for (const auto& [index, p] : o.deep) points.push_back(p);
    o.phi_e = FitVerticalPlane(points, keyframes[o.anchor].q_world_cam * Eigen::Vector3d::UnitX());
  }
  const auto on_object = [&](const SemanticLandmark& l) {
    const auto o = objects.find(l.track_id);
    if (o == objects.end() || o->second.deep.size() < 2) return false;
    const Eigen::Vector3d p = l.PointInWorld(keyframes);
    return std::abs(VerticalPlane::PlaneDistance(o->second.phi_e, p)) <= max_plane_distance_m &&
           DistanceToObject(o->second.deep, p) <= max_outside_m;
  };
  const size_t before = landmarks->size();
  landmarks->erase(std::remove_if(landmarks->begin(), landmarks->end(),
                                  [&](const SemanticLandmark& l) {
                                    return l.Classical() && (!l.triangulated || !on_object(l));
                                  }),
                   landmarks->end());
  return static_cast<int>(before - landmarks->size());
}

Result<SemanticBundleSummary> AdjustSemanticBundle(const Dataset& dataset,
                                                   const SemanticBundleOptions& options,
                                                   std::vector<KeyframeState>* keyframes,
                                                   std::vector<SemanticLandmark>* landmarks,
                                                   std::vector<LaneLandmark>* lanes,
                                                   std::vector<Eigen::Vector4d>* ground_planes,
                                                   std::vector<VerticalPlane>* vertical_planes) {
  SEMROAD_CHECK(options.Check().empty()) << options.Check();
  SEMROAD_CHECK(ground_planes->size() == keyframes->size()) << "one ground plane per keyframe";
  // The Cauchy losses are ours: Ceres would leak one no factor took (no landmarks).
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  const std::unique_ptr<ceres::LossFunction> lane_loss(new ceres::CauchyLoss(options.cauchy_scale));
  const std::unique_ptr<ceres::LossFunction> point_loss(
      new ceres::CauchyLoss(options.point_cauchy_scale));
  ceres::LossFunction* cauchy = point_loss.get();
  const Result<GnssInertialSummary> base =
      AddGnssInertialFactors(dataset, options.gnss_inertial, keyframes, &problem);
  if (!base.ok()) return base.error();
  const PinholeRadtanCamera& camera = dataset.camera_calibration.camera;
  SemanticBundleSummary summary;
  summary.keyframes = static_cast<int>(keyframes->size());
  std::vector<bool> plane_used(keyframes->size(), false);
  const auto pose = [&](int k) {
    KeyframeState& s = (*keyframes)[k];
    return std::pair<double*, double*>(s.q_world_cam.coeffs().data(), s.p_world_cam.data());
  };
  const auto use_plane = [&](int k) {
    if (!plane_used[k]) problem.AddParameterBlock((*ground_planes)[k].data(), 4, new PlaneManifold);
    plane_used[k] = true;
    return (*ground_planes)[k].data();
  };

  const auto add_upright_pole = [&](const std::vector<SemanticLandmark*>& points) {
    const double sigma_m = options.upright_sigma_m;
    const auto find = [&](int index) {
      const auto it = std::find_if(points.begin(), points.end(),
                                   [&](const SemanticLandmark* l) { return l->index == index; });
      return it == points.end() ? nullptr : *it;
    };
    SemanticLandmark* base = find(0);
    SemanticLandmark* top = find(1);
    if (base == nullptr || top == nullptr) return;
    if (base->anchor == top->anchor) {
      problem.AddResidualBlock(UprightPoleSameAnchorFactor::Create(sigma_m), cauchy,
                               pose(base->anchor).first, base->point.data(), top->point.data());
    } else {
      const auto [q_b, p_b] = pose(base->anchor);
      const auto [q_t, p_t] = pose(top->anchor);
      problem.AddResidualBlock(UprightPoleFactor::Create(sigma_m), cauchy, q_b, p_b,
                               base->point.data(), q_t, p_t, top->point.data());
    }
    ++summary.upright_factors;
  };

  std::map<int, std::vector<SemanticLandmark*>> poles;
  for (SemanticLandmark& l : *landmarks) {
    if (!l.triangulated) continue;
    if (l.Classical() && !options.classical_points) continue;
    ++summary.landmarks;
    if (l.Classical()) ++summary.classical_points;
    double* point = l.point.data();
    problem.AddParameterBlock(point, 3);
    problem.SetParameterLowerBound(point, 2, 1e-3);  // within 1 km, in front
    const auto [q_a, p_a] = pose(l.anchor);
    const Eigen::Vector3d p_world = l.PointInWorld(*keyframes);
    for (const KeypointObservation& o : l.observations) {
      if (o.keyframe == l.anchor) {
        problem.AddResidualBlock(AnchorReprojectionFactor::Create(o.pixel, o.sigma_px, camera),
                                 cauchy, point);
      } else {
        const auto [q_c, p_c] = pose(o.keyframe);
        problem.AddResidualBlock(PointReprojectionFactor::Create(o.pixel, o.sigma_px, camera),
                                 cauchy, q_a, p_a, q_c, p_c, point);
      }
      ++summary.reprojection_factors;
      if (!l.OnGround()) continue;
      // Eq. 7 in every keyframe that sees the ground point near enough for its plane to hold.
      if ((Inverse((*keyframes)[o.keyframe].T_world_cam()) * p_world).z() >
          options.coplanar_range_m)
        continue;
      if (o.keyframe == l.anchor) {
        problem.AddResidualBlock(GroundAnchorCoplanarFactor::Create(options.coplanar_sigma_m),
                                 cauchy, use_plane(o.keyframe), point);
      } else {
        const auto [q_c, p_c] = pose(o.keyframe);
        problem.AddResidualBlock(GroundCoplanarFactor::Create(options.coplanar_sigma_m), cauchy,
                                 use_plane(o.keyframe), q_c, p_c, q_a, p_a, point);
      }
      ++summary.ground_factors;
    }
    if (IsPoleClass(l.semantic_class)) poles[l.track_id].push_back(&l);
  }

  vertical_planes->clear();
  vertical_planes->reserve(poles.size());  // the blocks' addresses must not move
  for (auto& [track, points] : poles) {
    // The deep points place the plane; the classical ones only follow it.
    std::vector<Eigen::Vector3d> world, deep;
    for (const SemanticLandmark* l : points) {
      world.push_back(l->PointInWorld(*keyframes));
      if (!l->Classical()) deep.push_back(world.back());
    }
    if (deep.size() < 2) continue;  // one point fixes no plane: the plane would follow it
    // A sign's plane starts across the road at the keyframe nearest it, and is held near that
    // (PanelFacingFactor), where a keyframe is near enough to tell the road.
    const Eigen::Vector2d centre = HorizontalMean(deep);
    std::optional<Eigen::Vector2d> across;
    if (options.panel_facing_sigma_deg > 0.0 &&
        points.front()->semantic_class == SemanticClass::kSignPole)
      across = AcrossTheRoadNear(*keyframes, centre, options.panel_facing_max_m);
    const Eigen::Vector3d camera_x =
        (*keyframes)[points.front()->anchor].q_world_cam * Eigen::Vector3d::UnitX();
    vertical_planes->push_back(
        {track, across ? VerticalPlaneAlong(centre, *across) : FitVerticalPlane(deep, camera_x)});
    VerticalPlane& V = vertical_planes->back();
    for (size_t i = 0; i < points.size(); ++i) {
      const double distance = V.Distance(world[i]);
      if (std::abs(distance) > options.vertical_reject_m) continue;  // Sec. II-F: 0.3 m
      const auto [q_a, p_a] = pose(points[i]->anchor);
      problem.AddResidualBlock(VerticalCoplanarFactor::Create(options.coplanar_sigma_m), cauchy,
                               V.phi_e.data(), q_a, p_a, points[i]->point.data());
      ++summary.vertical_factors;
    }
    if (across && problem.HasParameterBlock(V.phi_e.data())) {
      problem.AddResidualBlock(
          PanelFacingFactor::Create(*across, options.panel_facing_sigma_deg * M_PI / 180.0), cauchy,
          V.phi_e.data());
      ++summary.panel_facing_factors;
    }
    if (options.upright_sigma_m > 0.0) add_upright_pole(points);
  }

  if (lanes != nullptr) {
    summary.lanes = static_cast<int>(lanes->size());
    summary.lane_samples = AddLaneFactors(camera, options.lane_factors, lane_loss.get(), use_plane,
                                          keyframes, lanes, &problem);
  }

  if (options.road_contact_sigma_m > 0.0) {
    const SE3& T_body_cam = dataset.camera_calibration.T_body_cam;
    const Eigen::Vector3d road_in_body(T_body_cam.translation().x(), T_body_cam.translation().y(),
                                       0.0);
    const Eigen::Vector3d road_under_camera = Inverse(T_body_cam) * road_in_body;
    for (size_t k = 0; k < keyframes->size(); ++k) {
      if (!plane_used[k]) continue;
      problem.AddResidualBlock(
          RoadContactFactor::Create(road_under_camera, options.road_contact_sigma_m), nullptr,
          (*ground_planes)[k].data());
      ++summary.road_contact_factors;
    }
  }
  if (options.level_across_sigma_deg > 0.0) {
    const Eigen::Vector3d lateral_in_camera =
        dataset.camera_calibration.T_body_cam.linear().transpose() * Eigen::Vector3d::UnitY();
    const double sigma_rad = options.level_across_sigma_deg * M_PI / 180.0;
    for (size_t k = 0; k < keyframes->size(); ++k) {
      if (!plane_used[k]) continue;
      problem.AddResidualBlock(RoadLevelAcrossFactor::Create(lateral_in_camera, sigma_rad), nullptr,
                               (*ground_planes)[k].data());
      ++summary.level_across_factors;
    }
  }

  Result<BatchSolveStats> solve =
      SolveBatch(&problem, options.max_iterations, options.threads, "semantic bundle adjustment",
                 BatchLinearSolver::kSparseSchur);
  if (!solve.ok()) return solve.error();
  summary.solve = solve.value();
  return summary;
}

}  // namespace semroad
