// End-to-end: the `calibrate` executable, its output files and its exit codes.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace {

struct CommandResult {
  int code;
  std::string output;  // stdout and stderr
};

CommandResult calibrate(const std::string& arguments) {
  const std::string command = std::string(CONTACTCAL_CALIBRATE) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) output.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

const std::string kParams =
    std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/params/glass_sphere_on_si_hertz.json";

TEST(Cli, SimulateImpactWritesACsvWithUnitsAndPrintsResults) {
  const std::string out = ::testing::TempDir() + "/impact.csv";
  std::remove(out.c_str());
  const CommandResult run = calibrate("simulate impact --params " + kParams + " -o " + out);
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_NE(run.output.find("normal_restitution"), std::string::npos);
  std::ifstream in(out);
  std::string line, header;
  while (std::getline(in, line))
    if (line.rfind("#", 0) != 0) {
      header = line;
      break;
    }
  EXPECT_EQ(header,
            "time[s],overlap[m],normal_force[N],tangential_force[N],velocity_x[m/s],velocity_z[m/"
            "s],spin_y[rad/s],plastic_overlap[m]");
}

TEST(Cli, BadInputExitsTwoWithOneMessage) {
  CommandResult run = calibrate("simulate impact --params " + kParams + " --set normal.restitution=2");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.output,
            "calibrate: error: " + kParams +
                " with --set normal.restitution=2: normal.hertz.restitution = 2 is out of range: "
                "expected (0, 1]\n");
  run = calibrate("simulate impact --params " + kParams + " --set protocol.normal_speed=-1");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.output,
            "calibrate: error: --set: protocol.impact.normal_speed = -1 m/s is out of range: "
            "expected > 0\n");
  run = calibrate("simulate impact --params /nonexistent.json");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.output.find("--params: File does not exist: /nonexistent.json"), std::string::npos)
      << run.output;
  run = calibrate("simulate nonsense");
  EXPECT_EQ(run.code, 2);
}

TEST(Cli, VersionAndHelp) {
  CommandResult run = calibrate("--version");
  EXPECT_EQ(run.code, 0);
  EXPECT_EQ(run.output.rfind("calibrate (contactcal) ", 0), 0u);
  run = calibrate("simulate impact --help");
  EXPECT_EQ(run.code, 0);
  EXPECT_NE(run.output.find("protocol.normal_speed [m/s] = 0.2"), std::string::npos);
}

TEST(Cli, DocsParameterTableIsTheModelsCommandOutput) {
  // docs/parameters.md must not drift from the code's parameter tables.
  const CommandResult run = calibrate("models --markdown");
  ASSERT_EQ(run.code, 0);
  std::ifstream in(std::string(CONTACTCAL_SOURCE_DIR) + "/docs/parameters.md");
  std::stringstream docs;
  docs << in.rdbuf();
  EXPECT_EQ(docs.str(), run.output) << "regenerate with: calibrate models --markdown -o docs/parameters.md";
}

}  // namespace
