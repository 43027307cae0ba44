// dem::Archive <-> HDF5: exact round trips, atomic writes, error messages naming what failed.
#include "io/h5_archive.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "io_test_support.hpp"

namespace {

using creepdem::dem::Archive;
using creepdem::io::H5Error;
using creepdem::io::read_archive;
using creepdem::io::write_archive;
using creepdem::io::write_archives;
using creepdem::io::testing::expect_identical;
using creepdem::io::testing::file_bytes;
using creepdem::io::testing::ScratchDir;
namespace fs = std::filesystem;

Archive special_values_archive() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  Archive a;
  a.reals["particles/x"] = {
      0.0,
      -0.0,
      inf,
      -inf,
      std::numeric_limits<double>::quiet_NaN(),
      -std::numeric_limits<double>::quiet_NaN(),
      std::bit_cast<double>(std::uint64_t{0x7ff0000000000001}),  // signalling NaN, payload 1
      std::bit_cast<double>(std::uint64_t{0x7ff8dead0000beef}),  // quiet NaN, odd payload
      std::numeric_limits<double>::denorm_min(),
      -std::numeric_limits<double>::denorm_min(),
      std::numeric_limits<double>::min() / 3.0,  // subnormal
      std::numeric_limits<double>::max(),
      std::numeric_limits<double>::lowest(),
      std::numeric_limits<double>::epsilon(),
      1.0 / 3.0,
  };
  a.reals["particles/empty"] = {};
  a.reals["deeply/nested/group/path/value"] = {42.5};
  a.ints["particles/id"] = {std::numeric_limits<std::int64_t>::min(),
                            std::numeric_limits<std::int64_t>::max(), 0, -1, 1};
  a.ints["contacts/empty"] = {};
  a.texts["provenance/note"] = "σ₁ − σ₃ = 12 MPa; 応力; 😀; line\nbreak";
  a.texts["provenance/empty"] = "";
  a.units["particles/x"] = "m";
  a.units["particles/empty"] = "µm";
  a.units["particles/id"] = "1";
  a.units["provenance/note"] = "";
  return a;
}

TEST(IoArchive, RoundTripIsBitExactForSpecialValues) {
  ScratchDir dir;
  const Archive a = special_values_archive();
  const std::string f = dir.file("special.h5");
  write_archive(f, a);
  expect_identical(a, read_archive(f));
}

TEST(IoArchive, RoundTripBelowNestedRootGroup) {
  ScratchDir dir;
  const Archive a = special_values_archive();
  const std::string f = dir.file("nested.h5");
  write_archive(f, a, "/runs/0/checkpoint");
  expect_identical(a, read_archive(f, "/runs/0/checkpoint"));
  // Spelling variants name the same group.
  expect_identical(a, read_archive(f, "runs/0/checkpoint/"));
}

TEST(IoArchive, EmptyArchiveRoundTrips) {
  ScratchDir dir;
  const std::string f = dir.file("empty.h5");
  write_archive(f, Archive{});
  expect_identical(Archive{}, read_archive(f));
}

TEST(IoArchive, SeveralArchivesInOneFileReadBackSeparately) {
  ScratchDir dir;
  Archive prov;
  prov.texts["git"] = "abc123";
  Archive series;
  series.reals["t"] = {0.0, 1.0, 2.0};
  series.units["t"] = "s";
  const Archive ckpt = special_values_archive();
  const std::string f = dir.file("multi.h5");
  write_archives(f, {{"/provenance", &prov}, {"/time_series", &series}, {"/checkpoint", &ckpt}});
  expect_identical(prov, read_archive(f, "/provenance"));
  expect_identical(series, read_archive(f, "/time_series"));
  expect_identical(ckpt, read_archive(f, "/checkpoint"));
  // From the root every key carries its group as prefix.
  const Archive all = read_archive(f);
  EXPECT_EQ(all.text("provenance/git"), "abc123");
  EXPECT_EQ(all.real("time_series/t"), series.real("t"));
  EXPECT_EQ(all.units.at("time_series/t"), "s");
  EXPECT_EQ(all.integer("checkpoint/particles/id"), ckpt.integer("particles/id"));
}

TEST(IoArchive, OverlappingGroupsAreRejected) {
  ScratchDir dir;
  const Archive a;
  const std::string f = dir.file("overlap.h5");
  EXPECT_THROW(write_archives(f, {{"/a", &a}, {"/a/b", &a}}), std::invalid_argument);
  EXPECT_THROW(write_archives(f, {{"/", &a}, {"/x", &a}}), std::invalid_argument);
  EXPECT_THROW(write_archives(f, {{"/x", &a}, {"x/", &a}}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(f));
}

TEST(IoArchive, InvalidArchiveListsEveryProblemAndWritesNothing) {
  ScratchDir dir;
  Archive a;
  a.reals["ok"] = {1.0};
  a.reals["a//b"] = {1.0};
  a.reals["/abs"] = {1.0};
  a.ints["ok"] = {1};
  a.reals["p"] = {1.0};
  a.reals["p/q"] = {1.0};
  a.texts["nul"] = std::string("a\0b", 3);
  a.units["ghost"] = "m";
  const auto errors = creepdem::io::validate_archive(a);
  EXPECT_EQ(errors.size(), 6u);
  const std::string f = dir.file("invalid.h5");
  try {
    write_archive(f, a);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    for (const char* needle : {"a//b", "/abs", "'ok' is used by more", "'p' is also the parent",
                               "'nul' contains a NUL", "'ghost'"}) {
      EXPECT_NE(m.find(needle), std::string::npos) << needle << " missing from: " << m;
    }
  }
  EXPECT_FALSE(fs::exists(f));
}

TEST(IoArchive, MissingDirectoryThrowsNamingTargetAndLeavesNoFile) {
  ScratchDir dir;
  const std::string f = dir.file("no/such/dir/out.h5");
  Archive a;
  a.reals["x"] = {1.0};
  try {
    write_archive(f, a);
    FAIL() << "expected H5Error";
  } catch (const H5Error& e) {
    EXPECT_EQ(e.file(), f);
    EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
    EXPECT_NE(e.operation().find("create temporary"), std::string::npos) << e.operation();
  }
  EXPECT_FALSE(fs::exists(dir.path() / "no"));
}

TEST(IoArchive, FailedWriteLeavesExistingTargetByteIdentical) {
  ScratchDir dir;
  const std::string f = dir.file("ckpt.h5");
  Archive old;
  old.reals["x"] = {1.0, 2.0};
  write_archive(f, old);
  const std::string before = file_bytes(f);
  ASSERT_FALSE(before.empty());
  // A directory squatting on this process's temporary name makes the HDF5 create fail.
  const std::string tmp = f + ".tmp-" + std::to_string(::getpid());
  fs::create_directory(tmp);
  Archive next;
  next.reals["x"] = {3.0};
  EXPECT_THROW(write_archive(f, next), H5Error);
  EXPECT_EQ(file_bytes(f), before);
  EXPECT_TRUE(fs::is_directory(tmp)) << "a temporary we did not create must not be removed";
  expect_identical(old, read_archive(f));
}

TEST(IoArchive, UnwritableDirectoryThrowsAndLeavesTargetIntact) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores directory permissions";
  ScratchDir dir;
  const fs::path sub = dir.path() / "ro";
  fs::create_directory(sub);
  const std::string f = (sub / "ckpt.h5").string();
  Archive old;
  old.ints["n"] = {7};
  write_archive(f, old);
  const std::string before = file_bytes(f);
  fs::permissions(sub, fs::perms::owner_read | fs::perms::owner_exec);
  Archive next;
  next.ints["n"] = {8};
  try {
    write_archive(f, next);
    ADD_FAILURE() << "expected H5Error";
  } catch (const H5Error& e) {
    EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
  fs::permissions(sub, fs::perms::owner_all);
  EXPECT_EQ(file_bytes(f), before);
}

TEST(IoArchive, FailedRenameRemovesTemporary) {
  ScratchDir dir;
  // A non-empty directory cannot be replaced by rename(2).
  const fs::path target = dir.path() / "occupied";
  fs::create_directories(target / "child");
  Archive a;
  a.reals["x"] = {1.0};
  try {
    write_archive(target.string(), a);
    FAIL() << "expected H5Error";
  } catch (const H5Error& e) {
    EXPECT_EQ(e.file(), target.string());
    EXPECT_NE(e.operation().find("rename"), std::string::npos) << e.what();
  }
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1u) << "temporary left behind";
}

TEST(IoArchive, OverwriteReplacesContentAndLeavesNoTemporary) {
  ScratchDir dir;
  const std::string f = dir.file("ckpt.h5");
  Archive first;
  first.reals["x"] = {1.0};
  first.texts["only_in_first"] = "gone after overwrite";
  write_archive(f, first);
  Archive second;
  second.reals["x"] = {2.0, 3.0};
  write_archive(f, second);
  expect_identical(second, read_archive(f));
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    names.push_back(entry.path().filename().string());
  }
  EXPECT_EQ(names, std::vector<std::string>{"ckpt.h5"});
}

// The whole-file checksum header: every changed, cut or added byte after it is refused before
// HDF5 reads the file; a file without the header (another writer) is read unless required.
TEST(IoArchive, WholeFileChecksumRefusesChangedTruncatedAndExtendedFiles) {
  ScratchDir dir;
  const std::string f = dir.file("sealed.h5");
  write_archive(f, special_values_archive());
  const std::string good = file_bytes(f);
  ASSERT_GT(good.size(), 512u);
  EXPECT_EQ(good.compare(0, 23, "creepdem-image-fnv1a64 "), 0);
  const auto refused = [&](std::string bytes, const std::string& why) {
    const std::string bad = dir.file("bad.h5");
    std::ofstream(bad, std::ios::binary | std::ios::trunc) << bytes;
    try {
      (void)read_archive(bad);
      ADD_FAILURE() << why << " was accepted";
    } catch (const H5Error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  };
  for (std::size_t at : {std::size_t{512}, good.size() / 2, good.size() - 1}) {
    std::string b = good;
    b[at] = static_cast<char>(b[at] ^ 0x01);
    refused(b, "a flipped byte at " + std::to_string(at));
  }
  refused(good.substr(0, good.size() - 1), "a truncated file");
  refused(good + std::string(1, '\0'), "an extended file");
  // The HDF5 image alone (no header) is an ordinary HDF5 file.
  const std::string plain = dir.file("plain.h5");
  std::ofstream(plain, std::ios::binary) << good.substr(512);
  expect_identical(special_values_archive(), read_archive(plain));
  EXPECT_THROW((void)read_archive(plain, "/", creepdem::io::Checksum::required), H5Error);
}

TEST(IoArchive, MissingFileErrorNamesFileAndGroup) {
  ScratchDir dir;
  const std::string f = dir.file("absent.h5");
  try {
    (void)read_archive(f, "/checkpoint");
    FAIL() << "expected H5Error";
  } catch (const H5Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(f), std::string::npos) << m;
    EXPECT_NE(m.find("/checkpoint"), std::string::npos) << m;
    EXPECT_EQ(e.object(), "/checkpoint");
  }
}

TEST(IoArchive, MissingGroupErrorNamesFileAndGroup) {
  ScratchDir dir;
  const std::string f = dir.file("present.h5");
  Archive a;
  a.reals["x"] = {1.0};
  write_archive(f, a, "/checkpoint");
  try {
    (void)read_archive(f, "/results/final");
    FAIL() << "expected H5Error";
  } catch (const H5Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(f), std::string::npos) << m;
    EXPECT_NE(m.find("/results/final"), std::string::npos) << m;
    EXPECT_EQ(e.file(), f);
  }
}

TEST(IoArchive, NotAnHdf5FileIsAnH5Error) {
  ScratchDir dir;
  const std::string f = dir.file("text.h5");
  std::ofstream(f) << "not hdf5\n";
  EXPECT_THROW((void)read_archive(f), H5Error);
}

TEST(IoArchive, FailuresPrintNothingToStderr) {
  ScratchDir dir;
  ::testing::internal::CaptureStderr();
  EXPECT_THROW((void)read_archive(dir.file("absent.h5")), H5Error);
  EXPECT_THROW(write_archive(dir.file("no/dir.h5"), Archive{}), H5Error);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "");
}

}  // namespace

// Checksums: a changed value is refused naming the file and dataset; a file without checksums
// (another writer, an older version) reads unless they are required.
TEST(IoArchive, ChecksumsCatchChangedBytesAndCanBeRequired) {
  ScratchDir dir;
  const std::string f = dir.file("sum.h5");
  Archive a;
  a.reals["state/x"] = {0.125, 0.25, 0.5, 1.0};
  a.ints["state/i"] = {7, 8, 9};
  a.texts["format"] = "t";
  write_archive(f, a);
  expect_identical(a, read_archive(f, "/", creepdem::io::Checksum::required));
  std::string b = file_bytes(f);
  const std::string needle(reinterpret_cast<const char*>(a.reals["state/x"].data()),
                           4 * sizeof(double));
  const auto at = b.find(needle);
  ASSERT_NE(at, std::string::npos);
  b[at + 9] = static_cast<char>(b[at + 9] ^ 0x01);  // 0.25 -> 0.25 + 1 ulp
  // Without the whole-file header (the HDF5 image alone) the dataset checksums are what
  // catches the change, naming the dataset.
  const std::string bad = dir.file("bad.h5");
  std::ofstream(bad, std::ios::binary) << b.substr(512);
  try {
    (void)read_archive(bad);
    ADD_FAILURE() << "a changed value was accepted";
  } catch (const H5Error& e) {
    EXPECT_EQ(e.file(), bad);
    EXPECT_EQ(e.object(), "/state/x");
    EXPECT_EQ(e.operation(), "verify checksum");
  }
  const std::string plain = dir.file("plain.h5");
  {
    auto file = creepdem::io::h5::File::create(plain, true);
    const std::vector<double> v{1.0, 2.0};
    (void)file.root().write_reals("x", v);
    file.close();
  }
  EXPECT_EQ(read_archive(plain).real("x").size(), 2u);
  try {
    (void)read_archive(plain, "/", creepdem::io::Checksum::required);
    ADD_FAILURE() << "a file without checksums was accepted as verified";
  } catch (const H5Error& e) {
    EXPECT_NE(std::string(e.what()).find("no whole-file checksum"), std::string::npos) << e.what();
  }
}
