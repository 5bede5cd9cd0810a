// SHA-256 for the provenance summary.json records: FIPS 180-4's test vectors, messages whose
// padding falls on each side of a block boundary against coreutils' sha256sum (an independent
// implementation), a file hashed in pieces against the whole, and an unreadable file named.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "rea/io/error.hpp"
#include "rea/io/sha256.hpp"
#include "support/hostile.hpp"

namespace {

namespace fs = std::filesystem;
using rea::io::sha256Hex;
using rea::io::sha256OfFile;

TEST(Sha256, FipsTestVectors) {
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256Hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

/// coreutils' digest of `path`.
std::string sha256sum(const std::string& path) {
  const auto r = rea::test::runCommand("sha256sum '" + path + "'");
  EXPECT_EQ(r.status, 0) << r.output;
  return r.output.substr(0, 64);
}

TEST(Sha256, FilesOfEveryPaddingCaseMatchSha256sum) {
  const rea::test::ScratchDir dir("sha256");
  std::mt19937 rng(7);
  // 55/56 and 63/64 bytes: the length fits in the last block or needs one more.
  for (size_t size : {0, 1, 55, 56, 57, 63, 64, 65, 119, 120, 128, 65535, 65536, 65537, 200003}) {
    std::string bytes(size, '\0');
    for (char& c : bytes) c = char(rng() & 0xff);
    const std::string file = (dir.path() / ("f" + std::to_string(size))).string();
    std::ofstream(file, std::ios::binary) << bytes;
    const std::string digest = sha256OfFile(file);
    EXPECT_EQ(digest, sha256sum(file)) << size;
    EXPECT_EQ(digest, sha256Hex(bytes)) << size;  // read in 64 KiB pieces or at once
  }
}

TEST(Sha256, UnreadableFileIsNamed) {
  const std::string missing = "/nonexistent/dir/input.trc";
  try {
    sha256OfFile(missing);
    FAIL() << "no error";
  } catch (const rea::io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
}

}  // namespace
