#include "contactcal/data/atomic_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "contactcal/contact/error.h"

namespace contactcal {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFile, ReplacesTheFileWholeAndLeavesNoTemporary) {
  const auto dir = std::filesystem::temp_directory_path() / "contactcal_atomic_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  write_file_atomically(dir / "a.csv", "old\n");
  write_file_atomically(dir / "a.csv", "new\n");
  EXPECT_EQ(slurp(dir / "a.csv"), "new\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);
  std::filesystem::remove_all(dir);
}

TEST(AtomicFile, AMissingDirectoryFailsWithThePathAndTheReason) {
  try {
    write_file_atomically("/nonexistent-dir/x.csv", "data");
    FAIL();
  } catch (const Error& error) {
    EXPECT_STREQ(error.what(),
                 "cannot write /nonexistent-dir/x.csv: No such file or directory (is the directory "
                 "there and writable?)");
  }
}

}  // namespace contactcal
