// The truth figures of `spherebench track` recomputed independently: over the rendered 4 s cut
// of the default scenario (seeker_omni4, double-sphere fisheyes, real MuJoCo + OSMesa), this test
// reads the files track wrote (observations.csv, points.csv, truth_errors.csv, tracks.yaml) and
// the dataset's own files (camchain, ground truth, depth maps read by OpenCV's PFM decoder), and
// with its own double-sphere projection (Usenko et al. 2018, eqs. 40–47), its own camchain reading
// and its own depth lookup recomputes every truth error: each point at the rendered range of its
// first observation's pixel, each later observation against that point's projection. None of the
// estimator's camera, rig, pose or depth code is used.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "spherebench/vio/pipeline/track_run.h"
#include "support/csv_rows.h"
#include "support/generated_sequence.h"
#include "support/temp_files.h"

namespace sb::vio {
namespace {

namespace fs = std::filesystem;

using test::csv_rows;

// A double-sphere camera, Kalibr order [xi alpha fu fv pu pv], and its pose in the body.
struct DsCamera {
  double xi = 0, alpha = 0, fx = 0, fy = 0, cx = 0, cy = 0;
  Eigen::Isometry3d T_body_cam = Eigen::Isometry3d::Identity();

  bool project(const Eigen::Vector3d& p, Eigen::Vector2d* uv) const {
    const double d1 = p.norm();
    const double zs = xi * d1 + p.z();
    const double d2 = std::sqrt(p.x() * p.x() + p.y() * p.y() + zs * zs);
    const double den = alpha * d2 + (1.0 - alpha) * zs;
    if (!(den > 0.0)) return false;
    *uv = Eigen::Vector2d(fx * p.x() / den + cx, fy * p.y() / den + cy);
    return true;
  }
  Eigen::Vector3d unproject(const Eigen::Vector2d& uv) const {
    const double mx = (uv.x() - cx) / fx, my = (uv.y() - cy) / fy, r2 = mx * mx + my * my;
    const double mz = (1.0 - alpha * alpha * r2) / (alpha * std::sqrt(1.0 - (2.0 * alpha - 1.0) * r2) + 1.0 - alpha);
    const double k = (mz * xi + std::sqrt(mz * mz + (1.0 - xi * xi) * r2)) / (mz * mz + r2);
    return (Eigen::Vector3d(k * mx, k * my, k * mz) - Eigen::Vector3d(0.0, 0.0, xi)).normalized();
  }
};

std::vector<DsCamera> read_camchain(const fs::path& file) {
  const YAML::Node y = YAML::LoadFile(file.string());
  std::vector<DsCamera> cams;
  for (int k = 0; y["cam" + std::to_string(k)]; ++k) {
    const YAML::Node c = y["cam" + std::to_string(k)];
    EXPECT_EQ(c["camera_model"].as<std::string>(), "ds");
    EXPECT_EQ(c["timeshift_cam_imu"].as<double>(), 0.0);  // the pose at the stamp is each camera's
    DsCamera d;
    const std::vector<double> i = c["intrinsics"].as<std::vector<double>>();
    d.xi = i[0], d.alpha = i[1], d.fx = i[2], d.fy = i[3], d.cx = i[4], d.cy = i[5];
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r) {
      for (int col = 0; col < 4; ++col) T(r, col) = c["T_cam_imu"][r][col].as<double>();
    }
    // Rigid inverse of T_cam_imu, its rotation re-orthonormalised (the file prints 16 digits).
    const Eigen::Matrix3d R = Eigen::Quaterniond(Eigen::Matrix3d(T.topLeftCorner<3, 3>())).normalized().toRotationMatrix();
    d.T_body_cam.linear() = R.transpose();
    d.T_body_cam.translation() = -R.transpose() * T.topRightCorner<3, 1>();
    cams.push_back(d);
  }
  return cams;
}

// The ground-truth body poses by stamp (the frames lie on its 200 Hz samples).
std::map<long long, Eigen::Isometry3d> read_poses(const fs::path& file) {
  std::map<long long, Eigen::Isometry3d> poses;
  for (const auto& r : csv_rows(file)) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(std::stod(r[4]), std::stod(r[5]), std::stod(r[6]), std::stod(r[7]))
                     .normalized()
                     .toRotationMatrix();
    T.translation() = Eigen::Vector3d(std::stod(r[1]), std::stod(r[2]), std::stod(r[3]));
    poses[std::stoll(r[0])] = T;
  }
  return poses;
}

// The rendered range at a sub-pixel position: bilinear in the four neighbours where they agree
// within 1 % (one surface), the definition track's truth uses (track_run.h), coded here anew.
std::optional<double> range_at(const cv::Mat& depth, const Eigen::Vector2d& uv) {
  const int u0 = static_cast<int>(std::floor(uv.x())), v0 = static_cast<int>(std::floor(uv.y()));
  if (u0 < 0 || v0 < 0 || u0 + 1 >= depth.cols || v0 + 1 >= depth.rows) return std::nullopt;
  const double a = depth.at<float>(v0, u0), b = depth.at<float>(v0, u0 + 1), c = depth.at<float>(v0 + 1, u0),
               d = depth.at<float>(v0 + 1, u0 + 1);
  const double lo = std::min({a, b, c, d}), hi = std::max({a, b, c, d});
  if (!(lo > 0.0) || hi > 1.01 * lo) return std::nullopt;
  const double fu = uv.x() - u0, fv = uv.y() - v0;
  return (1 - fv) * ((1 - fu) * a + fu * b) + fv * ((1 - fu) * c + fu * d);
}

TEST(TrackTruthIndependent, TruthErrorsRecomputedWithOwnProjectionAgreeWithTruthErrorsCsv) {
  const fs::path out = test::temp_path("out");
  TrackRunOptions o;
  o.dataset_dir = test::default_moving_cut();
  o.output_dir = out;
  o.overlay_every = 0;
  std::ostringstream summary, warnings;
  const TrackRunResult r = run_track(o, {}, summary, warnings);
  ASSERT_TRUE(r.truth.has_value());

  const fs::path mav0 = test::default_moving_cut() / "mav0";
  const std::vector<DsCamera> cams = read_camchain(test::default_moving_cut() / "camchain-imucam.yaml");
  ASSERT_EQ(cams.size(), 4u);
  const std::map<long long, Eigen::Isometry3d> poses = read_poses(mav0 / "state_groundtruth_estimate0" / "data.csv");
  const auto T_world_cam = [&](long long t, int cam) { return poses.at(t) * cams[cam].T_body_cam; };

  // Each point from its first observation (points.csv: id, created_t_ns, cam, u, v, …).
  std::map<long, Eigen::Vector3d> p_world;
  long without_depth = 0;
  std::map<std::pair<long long, int>, cv::Mat> depth_maps;
  for (const auto& row : csv_rows(out / "points.csv")) {
    const long id = std::stol(row[0]);
    const long long t = std::stoll(row[1]);
    const int cam = std::stoi(row[2]);
    const Eigen::Vector2d uv(std::stod(row[3]), std::stod(row[4]));
    cv::Mat& depth = depth_maps[{t, cam}];
    if (depth.empty()) {
      depth = cv::imread((mav0 / ("cam" + std::to_string(cam)) / "depth" / (std::to_string(t) + ".pfm")).string(),
                         cv::IMREAD_UNCHANGED);
      ASSERT_EQ(depth.type(), CV_32FC1);
    }
    const std::optional<double> range = range_at(depth, uv);
    if (!range) {
      ++without_depth;
      continue;
    }
    p_world[id] = T_world_cam(t, cam) * (*range * cams[cam].unproject(uv));
  }
  // Every later observation of those points (observations.csv: t_ns, cam, id, u, v).
  std::map<std::tuple<long long, long, int>, double> mine;
  std::map<long, long long> created;
  for (const auto& row : csv_rows(out / "points.csv")) created[std::stol(row[0])] = std::stoll(row[1]);
  for (const auto& row : csv_rows(out / "observations.csv")) {
    const long long t = std::stoll(row[0]);
    const int cam = std::stoi(row[1]);
    const long id = std::stol(row[2]);
    if (t == created.at(id) || !p_world.count(id)) continue;
    Eigen::Vector2d uv_true;
    if (!cams[cam].project(T_world_cam(t, cam).inverse() * p_world.at(id), &uv_true)) continue;
    mine[{t, id, cam}] = (Eigen::Vector2d(std::stod(row[3]), std::stod(row[4])) - uv_true).norm();
  }
  // truth_errors.csv: t_ns, id, cam, age, error_px — the same rows, the same errors.
  long rows = 0, matched = 0;
  double worst = 0.0;
  for (const auto& row : csv_rows(out / "truth_errors.csv")) {
    ++rows;
    const auto it = mine.find({std::stoll(row[0]), std::stol(row[1]), std::stoi(row[2])});
    if (it == mine.end()) continue;
    ++matched;
    worst = std::max(worst, std::abs(it->second - std::stod(row[4])));
  }
  std::printf("[ figures ] %ld truth_errors.csv rows, %zu recomputed, %ld matched, worst difference %.3g px; points "
              "without depth %ld here, %ld in tracks.yaml, of %zu points\n",
              rows, mine.size(), matched, worst, without_depth, r.truth->points_without_depth, created.size());
  EXPECT_GT(rows, 10000);
  EXPECT_EQ(static_cast<long>(mine.size()), rows);
  EXPECT_EQ(matched, rows);
  // Double precision through two implementations of the same geometry: agreement far below any
  // figure quoted (errors are given to 0.001 px); 1e-6 px leaves the round-off of a 2 m lever.
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(without_depth, r.truth->points_without_depth);
  // Points without a rendered range are reported and bounded: FAST corners lie on texture edges,
  // some on geometric silhouettes (the table, the boxes) where the four neighbours straddle two
  // surfaces (measured 43 of 586, 7.3 %); beyond 15 % the truth would stand on a biased sample.
  EXPECT_LE(r.truth->points_without_depth, static_cast<long>(0.15 * static_cast<double>(created.size())));
}

}  // namespace
}  // namespace sb::vio
