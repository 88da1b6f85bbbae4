// readFileText: a file written atomically reads back byte for byte (NULs
// and all); a file that is not there is nullopt, not an empty text.
#include <gtest/gtest.h>

#include <unistd.h>

#include <string>

#include "common/atomic_file.hpp"
#include "common/file_text.hpp"

namespace ugv {
namespace {

TEST(FileText, ReadsBackWhatWasWrittenAndTellsAMissingFileFromAnEmptyOne) {
  const std::string path = "/tmp/ugv_file_text_test." + std::to_string(::getpid());
  const std::string bytes = std::string("line one\nline two\n") + '\0' + "after a NUL";
  writeFileAtomically(path, bytes);
  EXPECT_EQ(readFileText(path), bytes);
  writeFileAtomically(path, "");
  EXPECT_EQ(readFileText(path), std::string());
  ::unlink(path.c_str());
  EXPECT_FALSE(readFileText(path).has_value());
}

}  // namespace
}  // namespace ugv
