// Runs every case of docs/errors.md through `calibrate` and compares exit code and message word
// for word: the catalogue and the code cannot drift apart.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace {

struct Case {
  std::string title, command, suffix, message;
  bool has_file = false;
  std::string input;
  int exit_code = 2;  // 2 bad input, 1 the work failed (the catalogue's "Exit code N:")
};

std::vector<Case> read_catalogue() {
  std::ifstream in(std::string(CONTACTCAL_SOURCE_DIR) + "/docs/errors.md");
  std::vector<Case> cases;
  std::string line;
  enum { none, input, message } block = none;
  while (std::getline(in, line)) {
    if (line.rfind("### ", 0) == 0) {
      cases.push_back({});
      cases.back().title = line.substr(4);
      block = none;
    } else if (cases.empty()) {
      continue;
    } else if (line.rfind("#", 0) == 0) {
      block = none;  // another heading: the messages tested elsewhere are not run here
    } else if (line.rfind("    $ calibrate ", 0) == 0) {
      cases.back().command = line.substr(16);
    } else if (line.rfind("FILE (", 0) == 0) {
      Case& c = cases.back();
      c.has_file = true;
      c.suffix = line.substr(6, line.find(')') - 6);
      block = line.find("empty") != std::string::npos ? none : input;
    } else if (line == "Exit code 2:" || line == "Exit code 1:") {
      cases.back().exit_code = line[10] - '0';
      block = message;
    } else if (line.rfind("    ", 0) == 0) {
      std::string& target = block == input ? cases.back().input : cases.back().message;
      if (block == none) continue;
      target += line.substr(4) + "\n";
    }
  }
  return cases;
}

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
}

TEST(ErrorCatalogue, EveryCaseExitsWithItsCodeAndMessage) {
  const std::vector<Case> cases = read_catalogue();
  std::size_t malformed = 0;
  for (const auto& c : cases) malformed += c.exit_code == 2;
  ASSERT_GE(malformed, 30u) << "issue 7 asks for at least 30 malformed inputs";
  const std::string root = ::testing::TempDir() + "/contactcal_errors_" + std::to_string(::getpid());
  const std::string params =
      std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/params/glass_sphere_on_si_hertz.json";
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    const std::string dir = root + "/case" + std::to_string(k + 1);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string file = dir + "/input" + c.suffix;
    if (c.has_file) std::ofstream(file) << c.input;
    std::string command = c.command;
    replace_all(command, "FILE", file);
    replace_all(command, "OUT", dir + "/out");
    replace_all(command, "PARAMS", params);
    // Standard error only: the message must be the one line there.
    const std::string shell = "cd " + dir + " && " + CONTACTCAL_CALIBRATE + " " + command +
                              " 2>&1 >/dev/null";
    FILE* pipe = popen(shell.c_str(), "r");
    std::string output;
    std::array<char, 4096> buffer;
    while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) output.append(buffer.data(), n);
    const int status = pclose(pipe);
    replace_all(output, file, "FILE");
    replace_all(output, dir, "DIR");
    replace_all(output, params, "PARAMS");
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == c.exit_code) << c.title << ": " << output;
    EXPECT_EQ(output, c.message) << c.title;
    // Bad input never leaves an output behind.
    EXPECT_FALSE(std::filesystem::exists(dir + "/out")) << c.title;
  }
  std::filesystem::remove_all(root);
}

}  // namespace
