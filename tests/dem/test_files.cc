// The files a run writes and the files a later run trusts (dem/io.h, dem/checked_file.h), on a
// shared machine: an atomic write never follows a link that someone planted at a name it
// would use, and a checked file is read as a regular file only.
#include "dem/checked_file.h"
#include "dem/digest.h"
#include "dem/io.h"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace fs = std::filesystem;
using namespace softimpact::dem;

namespace {

std::string folder(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("softimpact_files_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::string text_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

} // namespace

// FIPS 180-4's examples (and NIST's long-message one): the digest of the checked files.
TEST(Files, TheDigestIsSha256) {
  using softimpact::dem::sha256_hex;
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  // 56 bytes: the length no longer fits the first padding block.
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Files, AnAtomicWriteNeverFollowsALinkPlantedAtItsTemporaryName) {
  const std::string d = folder("planted");
  const std::string victim = d + "/victim.txt", target = d + "/cube.csv";
  std::ofstream(victim) << "the other user's\n";
  // The names a temporary of this process used to take: the path, ".tmp." and the pid.
  fs::create_symlink(victim, target + ".tmp." + std::to_string(::getpid()));
  write_text_atomically(target, "the cube\n");
  EXPECT_EQ(text_of(victim), "the other user's\n");
  EXPECT_EQ(text_of(target), "the cube\n");
  // Mode as for any new file of this process (0666 less the umask), not a temporary's 0600.
  std::ofstream(d + "/plain.txt") << "x";
  struct stat a {
  }, b{};
  ASSERT_EQ(::stat(target.c_str(), &a), 0);
  ASSERT_EQ(::stat((d + "/plain.txt").c_str(), &b), 0);
  EXPECT_EQ(a.st_mode & 0777, b.st_mode & 0777);
  int left = 0;
  for (const auto& e : fs::directory_iterator(d))
    left += e.path().filename().string().find(".tmp.") != std::string::npos &&
            !fs::is_symlink(e.symlink_status());
  EXPECT_EQ(left, 0) << "no temporary of the write is left";
}

TEST(Files, ACheckedFileIsReadAsARegularFileOnly) {
  const std::string d = folder("checked");
  const FileFormat f{"test", 1};
  const std::string file = d + "/entry", body = "the body\n";
  write_checked_file(file, f, "key 1", body);
  CheckedBody c = read_checked_file(file, f, "key 1");
  ASSERT_TRUE(c.ok()) << c.why;
  EXPECT_EQ(c.body, body);
  EXPECT_EQ(read_checked_file(file, f, "key 2").fault, CheckedBody::Fault::key);
  EXPECT_EQ(read_checked_file(file, FileFormat{"test", 2}, "key 1").fault,
            CheckedBody::Fault::format);
  EXPECT_EQ(read_checked_file(file, f, "key 1", 10).fault, CheckedBody::Fault::unreadable)
      << "over its bound";
  // A link (to the whole file even), a FIFO and a folder in the entry's place: refused at once,
  // never followed, waited on or read without end.
  fs::create_symlink(file, d + "/link");
  c = read_checked_file(d + "/link", f, "key 1");
  EXPECT_EQ(c.fault, CheckedBody::Fault::unreadable);
  EXPECT_EQ(c.why, "is a symbolic link");
  ASSERT_EQ(::mkfifo((d + "/fifo").c_str(), 0600), 0);
  c = read_checked_file(d + "/fifo", f, "key 1");
  EXPECT_EQ(c.fault, CheckedBody::Fault::unreadable);
  EXPECT_EQ(c.why, "is not a regular file");
  fs::create_directory(d + "/folder");
  EXPECT_EQ(read_checked_file(d + "/folder", f, "key 1").fault, CheckedBody::Fault::unreadable);
  // One byte of the body changed: its checksum says so.
  std::string bytes = text_of(file);
  bytes[bytes.size() - 2] = 'X';
  std::ofstream(file, std::ios::binary) << bytes;
  EXPECT_EQ(read_checked_file(file, f, "key 1").fault, CheckedBody::Fault::sum);
}
