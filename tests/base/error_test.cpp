// Error messages are safe to print: what they echo of an input cannot reach a terminal
// as escapes, and a huge echo is cut.
#include "fapkit/base/error.h"

#include <gtest/gtest.h>

namespace fapkit {
namespace {

TEST(Printable, EscapesControlsKeepsUtf8AndCuts) {
  EXPECT_EQ(printable("frame 12 \xE2\x89\xA5 0.75 \xE2\x80\xA6"), "frame 12 \xE2\x89\xA5 0.75 \xE2\x80\xA6");
  EXPECT_EQ(printable("\x1B[2J"), "\\x1B[2J");                        // clear screen
  EXPECT_EQ(printable("\x1B]0;title\x07"), "\\x1B]0;title\\x07");     // set the title
  EXPECT_EQ(printable("a\xC2\x9B" "2Jb"), "a\\xC2\\x9B2Jb");          // C1 CSI in UTF-8
  EXPECT_EQ(printable("\xFF\xFE"), "\\xFF\\xFE");                      // not UTF-8
  EXPECT_EQ(printable("line\nnext\r"), "line\\x0Anext\\x0D");
  EXPECT_EQ(printable(std::string(5000, '7'), 100), std::string(100, '7') + "… (4900 more bytes)");
}

TEST(Printable, ErrorsAreMadePrintable) {
  const Error e("expected a number, found '\x1B[2J'", "evil\x1B.csv", 3);
  EXPECT_STREQ(e.what(), "evil\\x1B.csv:3: expected a number, found '\\x1B[2J'");
  EXPECT_EQ(e.file(), "evil\x1B.csv");  // the name itself, for code that opens it
  const Error big(std::string(10'000'000, '9'));
  EXPECT_LT(std::string(big.what()).size(), 2100u);
}

}  // namespace
}  // namespace fapkit
