// SHA-256 against the FIPS 180-4 examples (NIST's published digests) and against the system's
// sha256sum on a file of every length around the block boundaries.
#include "base/sha256.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace halfcar {
namespace {

TEST(Sha256, GivesTheFipsExampleDigests) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// An independent implementation: coreutils' sha256sum, at lengths where the padding takes one
// block or two (55, 56, 63, 64 bytes ...).
TEST(Sha256, AgreesWithSha256sumAroundTheBlockBoundaries) {
  if (std::system("command -v sha256sum >/dev/null 2>&1") != 0) GTEST_SKIP() << "no sha256sum";
  const auto file = std::filesystem::temp_directory_path() /
                    ("halfcar_sha256_" + std::to_string(::getpid()));
  for (size_t n : {1, 54, 55, 56, 57, 63, 64, 65, 119, 120, 127, 128, 1000}) {
    std::string bytes;
    for (size_t i = 0; i < n; ++i) bytes += static_cast<char>((i * 37 + 11) % 256);
    std::ofstream(file, std::ios::binary) << bytes;
    FILE* pipe = popen(("sha256sum " + file.string()).c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    char digest[65] = {};
    ASSERT_EQ(std::fread(digest, 1, 64, pipe), 64u);
    pclose(pipe);
    EXPECT_EQ(Sha256Hex(bytes), std::string(digest)) << n << " bytes";
  }
  std::filesystem::remove(file);
}

// A seeded error: one byte changed changes the digest.
TEST(Sha256, OneChangedByteChangesTheDigest) {
  EXPECT_NE(Sha256Hex("{\"stiffness\": 20000}"), Sha256Hex("{\"stiffness\": 20001}"));
}

}  // namespace
}  // namespace halfcar
