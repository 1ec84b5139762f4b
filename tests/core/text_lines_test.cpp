#include "core/text_lines.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/slicer/cloud/cloud_test_support.h"

namespace cloudrp {
namespace {

TEST(TextLines, SplitsLfAndCrlfAndKeepsNumbersAndOffsets) {
  TextLines lines("a\r\nbb\n\nccc", "f.txt");
  TextLine l;
  ASSERT_TRUE(lines.next(l));
  EXPECT_EQ(l.text, "a");
  EXPECT_EQ(l.number, 1u);
  ASSERT_TRUE(lines.next(l));
  EXPECT_EQ(l.text, "bb");
  EXPECT_EQ(l.offset, 3u);
  ASSERT_TRUE(lines.next_nonblank(l));
  EXPECT_EQ(l.text, "ccc");
  EXPECT_EQ(l.number, 4u);
  EXPECT_FALSE(lines.next(l));
  EXPECT_EQ(lines.offset(), 10u);  // the end of the 10-byte buffer
}

TEST(TextLines, CapsTheLineLength) {
  const std::string s = std::string(100, 'x') + "\nok\n";  // outlives the cursor
  TextLines lines(s, "f.txt", 0, 1, 64);
  TextLine l;
  EXPECT_EQ(test::error_of([&] { lines.next(l); }), "f.txt: line 1: longer than 64 bytes: not a text file?");
  const std::string e = std::string(64, 'x') + "\r\n";
  TextLines exact(e, "f.txt", 0, 1, 64);
  EXPECT_TRUE(exact.next(l));
  EXPECT_EQ(l.text.size(), 64u);
}

TEST(TextLines, TokensAndExcerpts) {
  std::string_view rest = " \t1  two\r", tok;
  ASSERT_TRUE(next_token(rest, tok));
  EXPECT_EQ(tok, "1");
  ASSERT_TRUE(next_token(rest, tok));
  EXPECT_EQ(tok, "two");
  EXPECT_FALSE(next_token(rest, tok));
  EXPECT_EQ(excerpt("ab\x01'"), "'ab\\x01\\x27'");
  EXPECT_EQ(excerpt(std::string(40, 'a'), 4), "'aaaa...'");
}

}  // namespace
}  // namespace cloudrp
