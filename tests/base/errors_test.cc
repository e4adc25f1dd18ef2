#include "base/errors.h"

#include <gtest/gtest.h>

namespace halfcar {
namespace {

TEST(Errors, MessagesStayOnOneLineWhateverTheInputHeld) {
  // A JSON key may hold any character; a message naming it must still be the one line the CLI
  // prints (found by fuzzing the fit spec reader: fuzz/corpus/fit/regression_newline_in_key.json).
  const InputError e("/loops/0/f_m\n;m\"pm\r\t\x01\x7f: unknown key");
  EXPECT_STREQ(e.what(), "/loops/0/f_m\\n;m\"pm\\r\\t\\x01\\x7f: unknown key");
  EXPECT_STREQ(SolverError("a\nb").what(), "a\\nb");
  // UTF-8 text is left alone.
  EXPECT_STREQ(InputError("Bouc–Wen: 1 m²").what(), "Bouc–Wen: 1 m²");
}

TEST(Errors, APointerErrorKeepsThePointerAsGiven) {
  const InputError e = InputError::AtPointer("/a\nb", "bad");
  EXPECT_STREQ(e.what(), "/a\\nb: bad");
  EXPECT_EQ(e.pointer(), "/a\nb");
}

}  // namespace
}  // namespace halfcar
