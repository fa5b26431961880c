// Results plumbing: SHA-256 against the FIPS 180-4 test vectors (the
// manifest's digests), atomic results folders, CSV quoting. The JSON format is
// in test_results_format.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "results/results_writer.hpp"
#include "results/sha256.hpp"

namespace fs = std::filesystem;
using namespace astromic::results;

TEST(Sha256, FipsTestVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, FileDigestEqualsTextDigest) {
  const fs::path dir = fs::temp_directory_path() / "astromic_test_sha256_file";
  fs::create_directories(dir);
  // Longer than one read block, not a multiple of it.
  const std::string text(200000, 'a');
  { std::ofstream(dir / "f", std::ios::binary) << text; }
  EXPECT_EQ(sha256_file(dir / "f"), sha256_hex(text));
  EXPECT_EQ(sha256_file(dir / "missing"), "");
  fs::remove_all(dir);
}

TEST(ResultsWriter, NothingAppearsUnlessCommitted) {
  const fs::path dir = fs::temp_directory_path() / "astromic_writer_test";
  fs::remove_all(dir);
  {
    ResultsWriter writer(dir / "run", false);
    writer.write_text("results.json", "{}");
    EXPECT_FALSE(fs::exists(dir / "run"));
  }  // abandoned: e.g. the analysis threw
  EXPECT_FALSE(fs::exists(dir / "run"));
  for (const auto& item : fs::directory_iterator(dir))
    ADD_FAILURE() << "left over: " << item.path();
  {
    ResultsWriter writer(dir / "run", false);
    writer.write_text("results.json", "{}");
    writer.commit();
  }
  EXPECT_TRUE(fs::exists(dir / "run" / "results.json"));
  EXPECT_THROW(ResultsWriter(dir / "run", false), ResultsExistError);
  fs::remove_all(dir);
}

TEST(Csv, HeaderAndQuoting) {
  CsvTable t;
  t.columns = {"rotor_speed_rad_s", "label"};
  t.add_row({"1", "a,b"});
  EXPECT_EQ(t.to_string(), "rotor_speed_rad_s,label\n1,\"a,b\"\n");
}
