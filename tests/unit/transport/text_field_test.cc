// transport::SetText: texts into fixed message fields (text_field.h).
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "fdir/transport/text_field.h"

namespace fdir::transport {
namespace {

TEST(SetText, ShortTextIsCopiedWholeAndTheRestZeroed) {
  std::array<char, 16> field;
  field.fill('x');
  SetText(field, "abc");
  EXPECT_EQ(std::string(field.data()), "abc");
  for (size_t k = 3; k < field.size(); ++k) EXPECT_EQ(field[k], '\0') << k;
  SetText(field, std::string(15, 'y'));  // exactly the capacity: no cut
  EXPECT_EQ(std::string(field.data()), std::string(15, 'y'));
}

TEST(SetText, LongTextLosesItsMiddleNotItsEnd) {
  std::array<char, 160> field;
  const std::string text = "rejected: " + std::string(300, 'm') + ": gain in force kept";
  SetText(field, text);
  const std::string got(field.data());
  ASSERT_EQ(got.size(), 159u);
  EXPECT_EQ(got.substr(0, 10), "rejected: ");
  EXPECT_NE(got.find("..."), std::string::npos);
  EXPECT_EQ(got.substr(got.size() - 40), text.substr(text.size() - 40));
  EXPECT_EQ(field[159], '\0');
}

TEST(SetText, SmallFieldKeepsStartAndEnd) {
  std::array<char, 12> field;  // 11 characters: 4 + "..." + 4
  SetText(field, "0123456789abcdef");
  EXPECT_EQ(std::string(field.data()), "0123...cdef");
}

}  // namespace
}  // namespace fdir::transport
