#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "sensors/rig.h"
#include "sim/raycast/labeler.h"
#include "sim/render/camera_sensor.h"
#include "sim/render/frame_renderer.h"
#include "sim/scenario/frame_maker.h"
#include "sim/scenario/simulate_job.h"
#include "sim/scenario/world_job.h"
#include "tests/test_support.h"

namespace semroad::sim {
namespace {

// A camera at the origin looking north (+y), level.
SE3 LookingNorth() {
  SE3 T = SE3::Identity();
  T.linear() << 1, 0, 0,  //
      0, 0, 1,            //
      0, -1, 0;
  return T;
}

// No noise, vignetting or shadows: what the geometry alone draws.
RenderOptions NoiselessOptions() {
  RenderOptions options;
  options.scene.shadow_map_px = 0;
  options.effects.read_noise_dn = 0.0;
  options.effects.full_well_dn = 0.0;
  options.effects.vignetting = 0.0;
  return options;
}

// A black sky, lit from the camera.
Appearance LitFromTheCamera(const SE3& T_world_cam) {
  Appearance dark;
  dark.sun_direction_world = T_world_cam.linear() * Eigen::Vector3d(0, 0, -1);
  dark.sun_radiance = Eigen::Vector3f::Constant(1.0f);
  return dark;
}

TEST(RenderTest, MarkersLandWhereTheCalibratedCameraProjectsThem) {
  // Small bright disks facing the camera on a black background, across the whole image
  // (corners included, where the distortion is strongest). Their centroids in the rendered,
  // distorted frame must sit where PinholeRadtanCamera::Project puts their centres.
  constexpr double kTolPx = 0.5;  // the issue's bound
  const PinholeRadtanCamera camera = sensors::Ar0144Camera().Scaled(0.5);
  const SE3 T_world_cam = LookingNorth();
  World world;
  std::vector<Eigen::Vector2d> expected;
  int id = 1;
  for (double fu : {0.03, 0.25, 0.5, 0.75, 0.97}) {
    for (double fv : {0.04, 0.3, 0.6, 0.96}) {
      const Eigen::Vector2d pixel(fu * (camera.width - 1), fv * (camera.height - 1));
      const double depth = 8.0 + 4.0 * fu;
      const Eigen::Vector3d p_cam = camera.Unproject(pixel) * depth;
      const Eigen::Vector3d n = -p_cam.normalized();
      const Eigen::Vector3d a = n.cross(Eigen::Vector3d::UnitY()).normalized(), b = n.cross(a);
      const double radius = 3.0 * p_cam.norm() / camera.fx;  // about 3 px
      std::vector<Eigen::Vector3d> disk;
      for (int k = 0; k < 24; ++k) {
        const double t = 2.0 * M_PI * k / 24;
        disk.push_back(T_world_cam * (p_cam + radius * (std::cos(t) * a + std::sin(t) * b)));
      }
      Entity e;
      e.instance_id = id++;
      e.semantic_class = SemanticClass::kDiamond;  // drawn as white paint
      e.mesh.AddConvexPolygon(disk);
      world.entities.push_back(e);
      expected.push_back(*camera.Project(p_cam));
    }
  }
  FrameRenderer renderer(world, camera, NoiselessOptions());
  const cv::Mat image = renderer.Render({T_world_cam}, LitFromTheCamera(T_world_cam), {}, 1);

  cv::Mat gray, mask, labels, stats, centroids;
  cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  cv::threshold(gray, mask, 100, 255, cv::THRESH_BINARY);  // above the faint clouds
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids);
  ASSERT_EQ(n - 1, static_cast<int>(expected.size()));
  double worst = 0.0;
  for (int c = 1; c < n; ++c) {
    // Intensity-weighted centroid of the blob.
    double sum = 0, su = 0, sv = 0;
    for (int v = 0; v < gray.rows; ++v) {
      for (int u = 0; u < gray.cols; ++u) {
        if (labels.at<int>(v, u) != c) continue;
        const double w = gray.at<uint8_t>(v, u);
        sum += w;
        su += w * u;
        sv += w * v;
      }
    }
    const Eigen::Vector2d centroid(su / sum, sv / sum);
    double best = 1e9;
    for (const Eigen::Vector2d& e : expected) best = std::min(best, (e - centroid).norm());
    EXPECT_LT(best, kTolPx) << "blob at " << centroid.transpose();
    worst = std::max(worst, best);
  }
  std::printf("markers: worst centroid error %.3f px\n", worst);
}

TEST(RenderTest, SupersamplingKeepsALineThinnerThanAPixelWhole) {
  // A white line 0.6 px thick on black, crossing the rows at a slant as a side road's edge far
  // away does. Sampled once per pixel it is drawn only where it covers a pixel's centre, and
  // breaks into dashes; a camera's pixel integrates the light over its area, as 2x2 samples
  // (0.5 px apart, closer than the line is thick) do. Measured at 200 points along the line:
  // the brightest pixel within 2 px of each.
  const PinholeRadtanCamera camera = sensors::Ar0144Camera().Scaled(0.5);
  const SE3 T_world_cam = LookingNorth();
  constexpr double kDepthM = 10.0, kThicknessPx = 0.6, kSlope = 0.05;
  const auto on_line = [&](double f, double offset_px) {  // f in [0, 1] along the line
    const double u = camera.cx + (f - 0.5) * 0.6 * camera.width;
    const double v = camera.cy + kSlope * (u - camera.cx) + offset_px;
    return Eigen::Vector3d((u - camera.cx) / camera.fx * kDepthM,
                           (v - camera.cy) / camera.fy * kDepthM, kDepthM);
  };
  World world;
  Entity e;
  e.instance_id = 1;
  e.semantic_class = SemanticClass::kDiamond;  // drawn as white paint
  e.mesh.AddConvexPolygon(
      {T_world_cam * on_line(0, -kThicknessPx / 2), T_world_cam * on_line(1, -kThicknessPx / 2),
       T_world_cam * on_line(1, kThicknessPx / 2), T_world_cam * on_line(0, kThicknessPx / 2)});
  world.entities.push_back(e);
  const auto dark_points = [&](int supersampling) {
    RenderOptions options = NoiselessOptions();
    options.supersampling = supersampling;
    FrameRenderer renderer(world, camera, options);
    cv::Mat gray;
    cv::cvtColor(renderer.Render({T_world_cam}, LitFromTheCamera(T_world_cam), {}, 1), gray,
                 cv::COLOR_BGR2GRAY);
    std::vector<double> brightness;
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector2d p = *camera.Project(on_line(0.02 + 0.96 * i / 199.0, 0.0));
      double best = 0.0;
      for (int dv = -2; dv <= 2; ++dv) {
        for (int du = -2; du <= 2; ++du) {
          best =
              std::max<double>(best, gray.at<uint8_t>(static_cast<int>(std::lround(p.y())) + dv,
                                                      static_cast<int>(std::lround(p.x())) + du));
        }
      }
      brightness.push_back(best);
    }
    std::vector<double> sorted = brightness;
    std::sort(sorted.begin(), sorted.end());
    const double median = sorted[sorted.size() / 2];
    // A gap: darker than a third of the line's median brightness.
    return std::count_if(brightness.begin(), brightness.end(),
                         [&](double b) { return b < median / 3.0; });
  };
  const int gaps_one = dark_points(1), gaps_2x2 = dark_points(2);
  std::printf("line 0.6 px thick: %d of 200 points dark with 1 sample per pixel, %d with 2x2\n",
              gaps_one, gaps_2x2);
  EXPECT_GT(gaps_one, 15);  // the aliasing supersampling is there for (measured: 29)
  EXPECT_EQ(gaps_2x2, 0);
}

class TownFrames : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new Scenario(LoadScenario(testing::SourcePath("scenarios/town_loop.yaml")).value());
    world_ = new World(GenerateWorld(scenario_->world));
    trajectory_ = new Trajectory(
        DriveTrajectory(*scenario_, *world_, *scenario_->FindDrive("loc_summer")).value());
    maker_ = new FrameMaker(*scenario_, *world_);
  }
  static void TearDownTestSuite() {
    delete maker_;
    delete trajectory_;
    delete world_;
    delete scenario_;
  }
  static std::vector<double> Times() { return {8.0, 25.0, 40.0, 61.0, 90.0, 120.0, 150.0}; }
  void StartDrive() {
    maker_->StartDrive(*scenario_->FindDrive("loc_summer"), *trajectory_, Times());
  }
  static int64_t Ns(double t) {
    return kDriveEpochNs + static_cast<int64_t>(std::llround(t * 1e9));
  }

  static Scenario* scenario_;
  static World* world_;
  static Trajectory* trajectory_;
  static FrameMaker* maker_;
};
Scenario* TownFrames::scenario_ = nullptr;
World* TownFrames::world_ = nullptr;
Trajectory* TownFrames::trajectory_ = nullptr;
FrameMaker* TownFrames::maker_ = nullptr;

TEST_F(TownFrames, EmbreeVisibilityAgreesWithTheGlDepthBuffer) {
  // Every labelled keypoint, lane sample and dash corner of several frames: Embree's occlusion
  // ray against the rasterizer's depth buffer, rendered through the pinhole at three times the
  // resolution. The point counts as seen by GL when its depth lies within the depths of its
  // 3x3 neighbourhood (one pixel of road at 40 m spans metres of depth), a tolerance wide.
  constexpr double kMinAgreement = 0.99;  // the issue's bound
  StartDrive();
  const PinholeRadtanCamera& camera = scenario_->rig.camera;
  PinholeRadtanCamera pinhole = maker_->renderer().sensor().render_camera();
  pinhole.width *= 3;
  pinhole.height *= 3;
  pinhole.fx *= 3;
  pinhole.fy *= 3;
  pinhole.cx = 3 * (pinhole.cx + 0.5) - 0.5;
  pinhole.cy = 3 * (pinhole.cy + 0.5) - 0.5;
  SceneRenderOptions fine = scenario_->render.scene;
  fine.shadow_map_px = 0;
  SceneRenderer depth_renderer(*world_, pinhole, fine);
  int agree = 0, total = 0, visible = 0;
  for (double t : Times()) {
    const RenderedFrame frame = maker_->Make(t, Ns(t), 0);
    const SE3 T_world_cam = trajectory_->Pose(t) * scenario_->rig.T_body_cam;
    cv::Mat radiance, depth;
    depth_renderer.Render(T_world_cam, maker_->appearance(), maker_->TrafficAt(t), &radiance,
                          &depth);
    const auto check = [&](const KeypointLabel& k, double tolerance_m) {
      const Eigen::Vector3d p_cam = camera.Unproject(k.pixel) * k.depth_m;
      const Eigen::Vector2d q = *pinhole.Project(p_cam);
      const int u = static_cast<int>(std::lround(q.x())), v = static_cast<int>(std::lround(q.y()));
      float nearest = std::numeric_limits<float>::infinity(), farthest = 0.0f;
      for (int dv = -1; dv <= 1; ++dv) {
        for (int du = -1; du <= 1; ++du) {
          const int uu = std::clamp(u + du, 0, depth.cols - 1);
          const int vv = std::clamp(v + dv, 0, depth.rows - 1);
          nearest = std::min(nearest, depth.at<float>(vv, uu));
          farthest = std::max(farthest, depth.at<float>(vv, uu));
        }
      }
      const bool gl_visible =
          nearest - tolerance_m <= k.depth_m && k.depth_m <= farthest + tolerance_m;
      agree += gl_visible == k.visible;
      visible += k.visible;
      total += 1;
    };
    for (const ObjectLabel& o : frame.labels.objects) {
      const bool pole = IsPoleClass(o.semantic_class);
      for (const KeypointLabel& k : o.keypoints) check(k, pole ? 0.35 : 0.1);
    }
    for (const LaneLabel& l : frame.labels.lanes) {
      for (const KeypointLabel& s : l.samples) check(s, 0.1);
    }
    for (const CornerLabel& c : frame.labels.corners) check(c.point, 0.1);
  }
  ASSERT_GT(total, 1000);
  EXPECT_GT(visible, total / 4);
  EXPECT_LT(visible, total);  // traffic and objects hide some
  EXPECT_GE(static_cast<double>(agree) / total, kMinAgreement) << agree << " of " << total;
  std::printf("Embree and GL agree on %d of %d labelled points (%.2f %%)\n", agree, total,
              100.0 * agree / total);
}

TEST_F(TownFrames, TheSameFrameIsByteIdentical) {
  StartDrive();
  const RenderedFrame a = maker_->Make(40.0, Ns(40.0), 400);
  const RenderedFrame b = maker_->Make(40.0, Ns(40.0), 400);
  EXPECT_EQ(cv::norm(a.image, b.image, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.instances, b.instances, cv::NORM_INF), 0.0);
  EXPECT_EQ(LabelsToJson(a.labels), LabelsToJson(b.labels));
  // Another frame index draws other sensor noise.
  const RenderedFrame c = maker_->Make(40.0, Ns(40.0), 401);
  EXPECT_GT(cv::norm(a.image, c.image, cv::NORM_L1), 0.0);
}

TEST_F(TownFrames, PresetsChangeTheBackgroundAndKeepPaintDetectable) {
  StartDrive();
  std::vector<SemanticClass> class_of(65536, SemanticClass::kRoad);
  std::vector<bool> is_lane(65536, false);
  for (const Entity& e : world_->entities) class_of[e.instance_id] = e.semantic_class;
  for (const LaneMarking& m : world_->lanes) is_lane[m.instance_id] = true;
  const RenderedFrame reference = maker_->Make(40.0, Ns(40.0), 0);
  cv::Mat background(reference.instances.size(), CV_8U, cv::Scalar(0));
  cv::Mat paint = background.clone(), road = background.clone();
  for (int v = 0; v < background.rows; ++v) {
    for (int u = 0; u < background.cols; ++u) {
      const uint16_t id = reference.instances.at<uint16_t>(v, u);
      if (id == 0 || id >= kFirstTrafficInstanceId) continue;
      const SemanticClass c = class_of[id];
      if (is_lane[id]) {
        paint.at<uint8_t>(v, u) = 255;
      } else if (c == SemanticClass::kTerrain || c == SemanticClass::kTree) {
        background.at<uint8_t>(v, u) = 255;
      } else if (c == SemanticClass::kRoad) {
        road.at<uint8_t>(v, u) = 255;
      }
    }
  }
  // The road right beside the paint: what a lane detector contrasts it with.
  cv::Mat near_paint;
  cv::dilate(paint, near_paint, cv::Mat::ones(7, 7, CV_8U));
  cv::bitwise_and(near_paint, road, road);
  cv::erode(paint, paint, cv::Mat::ones(3, 3, CV_8U));  // paint pixels away from its edges
  ASSERT_GT(cv::countNonZero(background), 2000);
  ASSERT_GT(cv::countNonZero(paint), 300);

  std::map<Season, cv::Scalar> background_mean;
  for (Season s : kAllSeasons) {
    maker_->SetAppearance(MakeAppearance(s, s == Season::kNight ? 23.0 : 12.0, 30.0, 0.15));
    const cv::Mat image = maker_->Make(40.0, Ns(40.0), 0).image;
    cv::Mat gray;
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
    background_mean[s] = cv::mean(image, background);
    const double contrast = cv::mean(gray, paint)[0] - cv::mean(gray, road)[0];
    // 25 DN of paint-over-asphalt contrast is what a threshold on a gradient needs through the
    // sensor noise (1 DN read noise plus shot noise).
    EXPECT_GT(contrast, 25.0) << SeasonName(s);
    RecordProperty(std::string("paint_contrast_") + SeasonName(s), std::to_string(contrast));
  }
  const double change =
      cv::norm(background_mean[Season::kSummer] - background_mean[Season::kWinter]);
  // Snow on the grass and bare trees: the background's mean colour moves by far more than the
  // paint contrast changes (a summer map's background descriptors do not match in winter).
  EXPECT_GT(change, 60.0);
}

TEST_F(TownFrames, LabelsRoundTripThroughJson) {
  StartDrive();
  const RenderedFrame frame = maker_->Make(25.0, Ns(25.0), 0);
  ASSERT_FALSE(frame.labels.objects.empty());
  ASSERT_FALSE(frame.labels.lanes.empty());
  const std::string json = LabelsToJson(frame.labels);
  const Result<FrameLabels> back = ParseLabels(json, "frame.json");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(LabelsToJson(back.value()), json);
  const Result<FrameLabels> broken =
      ParseLabels(R"({"format": "semroad-labels", "version": 1, "appearance": "rain",
      "t_ns": 1, "width": 2, "height": 2, "objects": [{"instance_id": "x"}], "lanes": [],
      "corners": [], "others": []})",
                  "frame.json");
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.error().message.find("frame.json: objects[0]"), std::string::npos)
      << broken.error().message;
  EXPECT_FALSE(ParseLabels("{", "frame.json").ok());
}

TEST_F(TownFrames, TrafficKeepsClearOfTheEgoVehicle) {
  StartDrive();
  std::vector<double> times;
  for (double t = 0.0; t < trajectory_->duration_s(); t += 0.1) times.push_back(t);
  TrafficOptions options;
  options.density = 0.8;
  const Traffic traffic(*world_, *trajectory_, options, times, Random(5));
  ASSERT_GT(traffic.vehicles().size(), 20u);
  for (double t : times) {
    const SE3 T_ego_world = Inverse(trajectory_->Pose(t));
    for (const DynamicObject& o : traffic.At(t)) {
      const Eigen::Vector3d p = T_ego_world * o.T_world_object.translation();
      const bool leader = o.instance_id == traffic.vehicles().back().instance_id &&
                          traffic.vehicles().back().is_leader;
      // The leader drives ahead on the ego's own route, at least 14 m minus its half length.
      if (leader) {
        EXPECT_GT(p.x(), 10.0) << "t " << t;
      } else {
        EXPECT_FALSE(std::abs(p.x()) < options.clearance_along_m && std::abs(p.y()) < 2.0)
            << "vehicle " << o.instance_id << " at t " << t;
      }
    }
  }
}

// The photometric calibration the simulator writes (pcalib.txt) inverts what its sensor does:
// at a fixed gain without noise or vignetting, the exposure of a uniform light lies between
// the inverse response of the grey value it gives and of its neighbours (the 8-bit step).
TEST(RenderTest, TheInverseResponseUndoesTheSensorsResponse) {
  CameraEffectOptions effects;
  effects.read_noise_dn = 0.0;
  effects.full_well_dn = 0.0;
  effects.vignetting = 0.0;
  effects.min_gain = effects.max_gain = 1.0;
  const CameraSensor sensor(sensors::DefaultRig().camera.Scaled(0.05), effects);
  const std::vector<double> inverse = InverseResponse();
  ASSERT_EQ(inverse.size(), 256u);
  const double scale = inverse.back() / 2.4;  // the shoulder reaches 255 DN at an exposure of 2.4
  int checked = 0;
  for (double exposure = 0.01; exposure < 2.3; exposure *= 1.15) {
    const cv::Mat radiance(sensor.render_camera().height, sensor.render_camera().width, CV_32FC4,
                           cv::Scalar::all(exposure));
    const int dn = sensor.Expose(radiance, 1).at<cv::Vec3b>(0, 0)[1];
    ASSERT_GT(dn, 0);
    ASSERT_LT(dn, 255);
    EXPECT_GE(exposure * scale, inverse[dn - 1]) << "exposure " << exposure << ", " << dn << " DN";
    EXPECT_LE(exposure * scale, inverse[dn + 1]) << "exposure " << exposure << ", " << dn << " DN";
    ++checked;
  }
  EXPECT_GT(checked, 30);
}

}  // namespace
}  // namespace semroad::sim
