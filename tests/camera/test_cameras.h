// Parameter sets for the camera tests: real calibrations (shared/reference/calibrations.md) and
// the parameter sets of the Kalibr and Basalt camera tests (shared/design/cameras.md §4).
#pragma once

#include <string>
#include <vector>

#include "spherebench/core/camera/camera.h"

namespace sb::test {

struct NamedCamera {
  std::string name;
  Camera camera;
  // True when the image of the projection domain is bounded (pixels beyond the image of the domain
  // boundary cannot be lifted); false when it covers the whole plane (pinhole, Mei ξ ≤ 1).
  bool bounded_image;
};

template <typename Model>
Camera make(std::vector<double> intrinsics, std::vector<double> distortion, int w, int h) {
  return Camera(Model(intrinsics, distortion), w, h);
}

template <typename Model>
std::vector<NamedCamera> cameras_of();

template <>
inline std::vector<NamedCamera> cameras_of<Pinhole>() {
  return {{"euroc_cam0_no_distortion", make<Pinhole>({458.654, 457.296, 367.215, 248.375}, {}, 752, 480), false},
          {"kalibr_640x480", make<Pinhole>({400, 400, 320, 240}, {}, 640, 480), false}};
}
template <>
inline std::vector<NamedCamera> cameras_of<PinholeRadtan>() {
  return {{"euroc_cam0",
           make<PinholeRadtan>({458.654, 457.296, 367.215, 248.375},
                               {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05}, 752, 480), false},
          {"kalibr_harness",
           make<PinholeRadtan>({400, 400, 320, 240}, {-0.2, 0.13, 0.0005, 0.0005}, 640, 480), false}};
}
template <>
inline std::vector<NamedCamera> cameras_of<KannalaBrandt4>() {
  return {{"tumvi_cam0",
           make<KannalaBrandt4>({190.97847715128717, 190.9733070521226, 254.93170605935475, 256.8974428996504},
                                {0.0034823894022493434, 0.0007150348452162257, -0.0020532361418706202,
                                 0.00020293673591811182}, 512, 512), true},
          {"t265_cam0",
           make<KannalaBrandt4>({286.60144163375528, 286.4617087423328, 422.2765876951761, 395.2246466040553},
                                {-0.006762412326815424, 0.045170283325720008, -0.043515167278210638,
                                 0.008374959821591333}, 848, 800), true},
          {"hilti_cam0",
           make<KannalaBrandt4>({351.31400364193297, 351.4911744656785, 367.8522793375995, 253.8402144980996},
                                {-0.03696737352869157, -0.008917880497032812, 0.008912969593422046,
                                 -0.0037685977496087313}, 720, 540), true}};
}
template <>
inline std::vector<NamedCamera> cameras_of<PinholeFov>() {
  return {{"basalt_fov", make<PinholeFov>({379.045, 379.008, 505.512, 509.969}, {0.9259487501905697}, 1024, 1024), true},
          {"kalibr_w1", make<PinholeFov>({400, 400, 320, 240}, {1.0}, 640, 480), true}};
}
template <>
inline std::vector<NamedCamera> cameras_of<Mei>() {
  return {{"kalibr_xi0.9", make<Mei>({0.9, 400, 400, 320, 240}, {}, 640, 480), false},
          {"xi2_branch", make<Mei>({2.0, 1100, 1100, 640, 360}, {}, 1280, 720), true}};
}
template <>
inline std::vector<NamedCamera> cameras_of<MeiRadtan>() {
  return {{"quad_cam0",
           make<MeiRadtan>({2.0049454939611144, 1100.7576209311985, 1100.7553892778865, 633.4406713878041,
                            385.55567241428605},
                           {-0.23329725249619607, 0.33143720745911415, 0.0006446556832693709,
                            -0.000943259726244044}, 1280, 720), true},
          {"tumvi_mei_cam0",
           make<MeiRadtan>({1.7921879013, 533.340727445877, 533.2556495307942, 254.64689387916482,
                            256.4835490935692},
                           {-0.05972430882700243, 0.17468739202093328, 0.000737218969875311,
                            0.000574074894976456}, 512, 512), true},
          {"kalibr_xi0.9_radtan",
           make<MeiRadtan>({0.9, 400, 400, 320, 240}, {-0.2, 0.13, 0.0005, 0.0005}, 640, 480), false}};
}
template <>
inline std::vector<NamedCamera> cameras_of<DoubleSphere>() {
  return {{"tumvi_ds_cam0",
           make<DoubleSphere>({-0.17213086034353243, 0.5931177593944744, 158.28600034966977, 158.2743455478755,
                               254.96116578191653, 256.8894394501779}, {}, 512, 512), true},
          {"euroc_ds_cam0",
           make<DoubleSphere>({-0.2409573942178872, 0.566996899163044, 349.7560023050409, 348.72454229977037,
                               365.89440762590149, 249.32995565708704}, {}, 752, 480), true},
          {"seeker_206deg", make<DoubleSphere>({-0.2, 0.6, 150, 150, 319.5, 239.5}, {}, 640, 480), true},
          {"basalt_ds", make<DoubleSphere>({-0.075347, 0.743925, 402.5, 400, 505, 509}, {}, 1024, 1024), true}};
}
template <>
inline std::vector<NamedCamera> cameras_of<Eucm>() {
  return {{"tumvi_eucm_cam0",
           make<Eucm>({0.6291060881178562, 1.0418067381860868, 191.14799836282189, 191.13150963902818,
                       254.9585771534443, 256.88154645599448}, {}, 512, 512), true},
          {"euroc_eucm_basalt",
           make<Eucm>({0.5903365915227143, 1.127468196965374, 460.76484651566468, 459.4051018049483,
                       365.8937161309615, 249.33499869752445}, {}, 752, 480), true},
          {"alpha_below_half", make<Eucm>({0.4, 1.2, 300, 300, 320, 240}, {}, 640, 480), false}};
}

}  // namespace sb::test
