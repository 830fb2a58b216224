// spherebench: one program, git-style subcommands (camera, sim, pano, vio, eval; later study).
#include <iostream>
#include <string>
#include <vector>

#include "commands.h"
#include "spherebench/core/common/error.h"

namespace {

constexpr const char* kUsage =
    "usage: spherebench <command> [options]\n"
    "\n"
    "SphereBench " SPHEREBENCH_VERSION ": simulation-in-the-loop test bench for multi-camera VIO.\n"
    "\n"
    "commands:\n"
    "  camera    inspect rigs, project and unproject points through camera models\n"
    "  sim       generate a synthetic multi-camera sequence (EuRoC/ASL + Kalibr + truth)\n"
    "  pano      panorama, features and cross-camera triangulation of one dataset frame\n"
    "  vio       run the estimator on a sequence (--truth-features: the simulator's truth tracks)\n"
    "  eval      ATE, RPE and NEES of an estimated trajectory against ground truth\n"
    "\n"
    "Run 'spherebench <command> --help' for a command's options.\n";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string command = args.front();
  args.erase(args.begin());
  if (command == "--help" || command == "-h" || command == "help") {
    std::cout << kUsage;
    return 0;
  }
  if (command == "--version") {
    std::cout << "spherebench " SPHEREBENCH_VERSION "\n";
    return 0;
  }
  sb::cli::Streams io{std::cin, std::cout, std::cerr};
  try {
    if (command == "camera") return sb::cli::run_camera(args, io);
    if (command == "pano") return sb::cli::run_pano(args, io);
    if (command == "eval") return sb::cli::run_eval(args, io);
    if (command == "vio") return sb::cli::run_vio(args, io);
#ifdef SPHEREBENCH_HAVE_SIM
    if (command == "sim") return sb::cli::run_sim(args, io);
#else
    if (command == "sim") throw sb::InputError("this build has no simulator (SPHEREBENCH_BUILD_SIM=OFF)");
#endif
    std::cerr << "spherebench: unknown command '" << command << "'\n\n" << kUsage;
    return 2;
  } catch (const sb::InputError& e) {
    std::cerr << "spherebench " << command << ": error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "spherebench " << command << ": internal error: " << e.what() << "\n";
    return 1;
  }
}
