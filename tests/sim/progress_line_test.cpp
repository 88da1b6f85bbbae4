// ProgressLine draws on a terminal only: nothing on a file or pipe, the
// slot count and a clearing sequence on a pseudo-terminal.
#include "sim/core/progress_line.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace ugv {
namespace {

TEST(ProgressLine, DrawsNothingOnAFile) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  {
    ProgressLine progress(file, "run", 10);
    EXPECT_FALSE(progress.enabled());
    for (long k = 1; k <= 10; ++k) progress.update(k);
  }
  EXPECT_EQ(std::ftell(file), 0L);
  std::fclose(file);
}

TEST(ProgressLine, DrawsTheSlotsOnATerminalAndClearsTheLine) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  std::FILE* terminal = std::fopen(::ptsname(master), "w");
  ASSERT_NE(terminal, nullptr);
  {
    ProgressLine progress(terminal, "circle", 40);
    EXPECT_TRUE(progress.enabled());
    progress.update(40);  // the last step is always drawn
  }
  std::fclose(terminal);
  char buffer[512];
  const ssize_t n = ::read(master, buffer, sizeof buffer);
  ::close(master);
  ASSERT_GT(n, 0);
  const std::string text(buffer, static_cast<std::size_t>(n));
  EXPECT_NE(text.find("circle: slot 40/40 (100 %)"), std::string::npos) << text;
  EXPECT_NE(text.rfind("\r\033[K"), std::string::npos);  // cleared at the end
}

}  // namespace
}  // namespace ugv
