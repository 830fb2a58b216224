// The spherebench program's command line as a whole: every command's help, and how unknown
// options, missing values, bad values and unknown commands are refused (exit status 2, one line
// naming what was wrong). The commands' own behaviour is in cli_camera_test, cli_pano_test,
// cli_vio_test and cli_eval_test.
#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "support/run_spherebench.h"
#include "support/temp_files.h"

namespace sb {
namespace {

using Args = std::vector<std::string>;

// Each command with its help arguments and the options its help must name.
struct CommandOptions {
  Args command;
  std::vector<const char*> options;
};

std::vector<CommandOptions> every_command() {
  std::vector<CommandOptions> commands = {
      {{}, {"camera", "pano", "vio", "eval", "--help", "--version"}},
      {{"camera"}, {"info", "project", "unproject", "list", "--help"}},
      {{"camera", "info"}, {"RIG", "--yaml"}},
      {{"camera", "project"}, {"RIG", "CAM X Y Z"}},
      {{"camera", "unproject"}, {"RIG", "CAM U V"}},
      {{"camera", "list"}, {"--help"}},
      {{"pano"}, {"DATASET", "-o, --output OUTDIR", "--frame N", "--t-ns", "--rig RIG", "--config FILE", "--set K=V"}},
      {{"vio"},
       {"DATASET", "--truth-features", "-o, --output OUTDIR", "--pixel-sigma PX", "--seed N", "--init MODE",
        "--rig RIG", "--imu FILE", "--max-frames N", "--threads N", "--config FILE", "--set K=V", "--quiet"}},
      {{"eval"},
       {"--gt PATH", "--est PATH", "-o, --output OUTDIR", "--align MODE", "--max-dt SECONDS", "--rpe-lengths",
        "--covariance FILE"}},
  };
#ifdef SPHEREBENCH_HAVE_SIM
  commands.push_back({{"sim"}, {"SCENARIO.yaml", "-o, --output OUTDIR", "--quiet", "mav0/imu0/data.csv"}});
  commands.front().options.push_back("sim");
#endif
  return commands;
}

Args with(Args args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

TEST(CliProgram, HelpOfEveryCommandExitsZeroAndNamesItsOptions) {
  for (const CommandOptions& c : every_command()) {
    for (const char* flag : {"--help", "-h"}) {
      const test::ProgramRun r = test::run_spherebench(with(c.command, {flag}));
      const std::string shown = ::testing::PrintToString(with(c.command, {flag}));
      EXPECT_EQ(r.exit_code, 0) << shown << "\n" << r.err;
      EXPECT_EQ(r.err, "") << shown;
      EXPECT_EQ(r.out.rfind("usage: spherebench", 0), 0u) << shown << "\n" << r.out;
      for (const char* option : c.options) EXPECT_NE(r.out.find(option), std::string::npos) << shown << ": " << option;
    }
  }
}

TEST(CliProgram, HelpWordAndVersionExitZero) {
  const test::ProgramRun help = test::run_spherebench({"help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_EQ(help.out, test::run_spherebench({"--help"}).out);
  const test::ProgramRun version = test::run_spherebench({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("spherebench ", 0), 0u) << version.out;
  EXPECT_EQ(version.out.find('\n'), version.out.size() - 1) << "one line: " << version.out;
}

TEST(CliProgram, WithoutACommandItPrintsTheUsageAndExitsTwo) {
  const test::ProgramRun r = test::run_spherebench({});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err.rfind("usage: spherebench", 0), 0u) << r.err;
}

TEST(CliProgram, UnknownCommandExitsTwoNamingIt) {
  const test::ProgramRun r = test::run_spherebench({"frobnicate"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown command 'frobnicate'"), std::string::npos) << r.err;
  const test::ProgramRun camera = test::run_spherebench({"camera", "frobnicate", "seeker_omni4"});
  EXPECT_EQ(camera.exit_code, 2);
  EXPECT_NE(camera.err.find("unknown subcommand 'camera frobnicate', expected info, project, unproject, coverage, random or list"),
            std::string::npos)
      << camera.err;
}

TEST(CliProgram, UnknownOptionExitsTwoNamingIt) {
  const std::string out = test::temp_path("out").string();
  const std::vector<Args> cases = {
      {"--frobnicate"},
      {"camera", "info", "seeker_omni4", "--frobnicate"},
      {"pano", "DATASET", "-o", out, "--frobnicate"},
      {"vio", "SEQUENCE", "--truth-features", "-o", out, "--frobnicate"},
      {"eval", "--gt", "a", "--est", "b", "-o", out, "--frobnicate"},
#ifdef SPHEREBENCH_HAVE_SIM
      {"sim", "SCENARIO.yaml", "-o", out, "--frobnicate"},
#endif
  };
  for (const Args& args : cases) {
    const test::ProgramRun r = test::run_spherebench(args);
    EXPECT_EQ(r.exit_code, 2) << ::testing::PrintToString(args);
    EXPECT_EQ(r.err.rfind("spherebench", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("--frobnicate"), std::string::npos) << r.err;
  }
}

TEST(CliProgram, OptionWithoutItsValueExitsTwoNamingIt) {
  const std::vector<std::pair<Args, const char*>> cases = {
      {{"pano", "DATASET", "-o"}, "--output"},
      {{"pano", "DATASET", "-o", "x", "--frame"}, "--frame"},
      {{"vio", "SEQUENCE", "--truth-features", "-o", "x", "--seed"}, "--seed"},
      {{"vio", "SEQUENCE", "--truth-features", "-o", "x", "--set"}, "--set"},
      {{"eval", "--gt", "a", "--est", "b", "-o", "x", "--max-dt"}, "--max-dt"},
  };
  for (const auto& [args, option] : cases) {
    const test::ProgramRun r = test::run_spherebench(args);
    EXPECT_EQ(r.exit_code, 2) << ::testing::PrintToString(args);
    EXPECT_NE(r.err.find(std::string(": error: ") + option + ": 1 required"), std::string::npos) << r.err;
  }
}

TEST(CliProgram, MissingRequiredArgumentExitsTwoNamingIt) {
  const std::vector<std::pair<Args, const char*>> cases = {
      {{"camera", "info"}, "RIG is required"},
      {{"pano", "-o", "x"}, "DATASET is required"},
      {{"pano", "DATASET"}, "--output is required"},
      {{"vio", "--truth-features", "-o", "x"}, "DATASET is required"},
      {{"vio", "SEQUENCE", "--truth-features"}, "--output is required"},
      {{"eval", "--est", "b", "-o", "x"}, "--gt is required"},
#ifdef SPHEREBENCH_HAVE_SIM
      {{"sim", "-o", "x"}, "SCENARIO.yaml is required"},
#endif
  };
  for (const auto& [args, message] : cases) {
    const test::ProgramRun r = test::run_spherebench(args);
    EXPECT_EQ(r.exit_code, 2) << ::testing::PrintToString(args);
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
}

TEST(CliProgram, BadValuesExitTwoSayingWhatWasExpected) {
  // The values are checked while the command line is read, before any file: the paths need not exist.
  const std::vector<std::pair<Args, const char*>> cases = {
      {{"pano", "DATASET", "-o", "x", "--frame", "-1"}, "--frame: expected a non-negative integer, got '-1'"},
      {{"pano", "DATASET", "-o", "x", "--frame", "2.5"}, "--frame: expected a non-negative integer, got '2.5'"},
      {{"pano", "DATASET", "-o", "x", "--t-ns", "12abc"}, "--t-ns: expected an integer timestamp in ns, got '12abc'"},
      {{"pano", "DATASET", "-o", "x", "--frame", "1", "--t-ns", "5"}, "--frame excludes --t-ns"},
      {{"vio", "SEQUENCE", "--truth-features", "-o", "x", "--pixel-sigma", "nan"},
       "--pixel-sigma: expected a number of pixels >= 0, got 'nan'"},
      {{"vio", "SEQUENCE", "--truth-features", "-o", "x", "--seed", "-3"},
       "--seed: expected a non-negative integer, got '-3'"},
      {{"eval", "--gt", "a", "--est", "b", "-o", "x", "--max-dt", "1e400"},
       "--max-dt: expected a positive number of seconds, got '1e400'"},
      {{"eval", "--gt", "a", "--est", "b", "-o", "x", "--rpe-lengths", "1,2,-5"},
       "--rpe-lengths: expected comma-separated positive lengths in metres, got '-5' in '1,2,-5'"},
  };
  for (const auto& [args, message] : cases) {
    const test::ProgramRun r = test::run_spherebench(args);
    EXPECT_EQ(r.exit_code, 2) << ::testing::PrintToString(args);
    EXPECT_NE(r.err.find(message), std::string::npos) << ::testing::PrintToString(args) << "\n" << r.err;
  }
}

TEST(CliProgram, UnknownSetKeyExitsTwoNamingIt) {
  // The configuration is resolved before the sequence is read: the folder need not exist.
  const test::ProgramRun r = test::run_spherebench({"vio", test::temp_path("no_sequence").string(), "--truth-features",
                                                    "-o", test::temp_path("out").string(), "--set", "eskf.no_such_key=1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("spherebench vio: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("eskf: unknown field 'no_such_key'"), std::string::npos) << r.err;
}

TEST(CliProgram, EachSetTakesExactlyOneValue) {
  // The word after `--set K=V` is the sequence folder again, not a second override: the run goes
  // on to look for that folder.
  const std::string sequence = test::temp_path("no_sequence").string();
  const test::ProgramRun r = test::run_spherebench({"vio", "--set", "eskf.policy=window", sequence, "--truth-features",
                                                    "-o", test::temp_path("out").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no such sequence folder"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(sequence), std::string::npos) << r.err;
}

}  // namespace
}  // namespace sb
