#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

#include "campaign/io/atomic_file.hpp"
#include "campaign/io/h5_io.hpp"
#include "core/error.hpp"
#include "tests/support/input_error.hpp"

namespace fs = std::filesystem;
using dicamp::RunError;
using namespace dicamp::campaign;

namespace {

std::string scratch(const std::string& name) {
  const fs::path dir = fs::path(DICAMP_TEST_TMP) / "h5_io";
  fs::create_directories(dir);
  return (dir / name).string();
}

template <class F>
std::string run_error(F&& f) {
  return dicamp::test::error_of<RunError>(f);
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST(H5Io, RoundTripDoublesInt64sStringsAndAttributes) {
  const std::string path = scratch("roundtrip.h5");
  const std::vector<double> d = {0.0, -1.5, 1.0 / 3.0, std::numeric_limits<double>::max(),
                                 std::numeric_limits<double>::denorm_min()};
  const std::vector<std::int64_t> n = {0, -1, std::numeric_limits<std::int64_t>::max(),
                                       std::numeric_limits<std::int64_t>::min()};
  const std::vector<std::string> s = {"surge", "", "Größe ✓", "a much longer string with spaces"};
  {
    H5Writer w(path);
    w.create_group("/case/meta");
    w.create_group("/case/meta");  // idempotent
    w.write("/case/motion", d);
    w.write("case/counts", n);  // relative == absolute
    w.write_strings("/case/meta/dof_names", s);
    w.write("/deep/er/x", std::span<const double>(d.data(), 2));  // parents created
    w.set_attr("/", "dicamp_version", "0.1.0");
    w.set_attr("/", "seed", std::int64_t{42});
    w.set_attr("/case", "hs_m", 2.5);
    w.set_attr("/case", "steps", 1000);            // int -> int64
    w.set_attr("/case", "cases", std::size_t{7});  // size_t -> int64
    w.set_attr("/case/motion", "unit", std::string_view("m"));
    w.set_attr("/case", "hs_m", 3.5);  // replaces
    w.set_attr("/case", "empty", "");
    w.close();
    w.close();  // no-op
    EXPECT_THROW(w.write("/more", d), RunError);
  }
  H5Reader r(path);
  std::vector<std::size_t> dims;
  EXPECT_EQ(r.read_doubles("/case/motion", &dims), d);
  EXPECT_EQ(dims, std::vector<std::size_t>{d.size()});
  EXPECT_EQ(r.read_int64s("/case/counts"), n);
  EXPECT_EQ(r.read_strings("/case/meta/dof_names"), s);
  EXPECT_EQ(r.read_doubles("/deep/er/x").size(), 2u);
  EXPECT_EQ(r.attr_string("/", "dicamp_version"), "0.1.0");
  EXPECT_EQ(r.attr_int("/", "seed"), 42);
  EXPECT_EQ(r.attr_double("/case", "hs_m"), 3.5);
  EXPECT_EQ(r.attr_int("/case", "steps"), 1000);
  EXPECT_EQ(r.attr_int("/case", "cases"), 7);
  EXPECT_EQ(r.attr_double("/case", "steps"), 1000.0);  // integer attribute read as double
  EXPECT_EQ(r.attr_string("/case/motion", "unit"), "m");
  EXPECT_EQ(r.attr_string("/case", "empty"), "");
  EXPECT_TRUE(r.has_attr("/case", "hs_m"));
  EXPECT_FALSE(r.has_attr("/case", "tp_s"));
  EXPECT_FALSE(r.has_attr("/nope", "x"));
  EXPECT_TRUE(r.exists("/"));
  EXPECT_TRUE(r.exists("/case/meta/dof_names"));
  EXPECT_TRUE(r.exists("case/meta"));
  EXPECT_FALSE(r.exists("/case/nothing"));
  EXPECT_FALSE(r.exists("/missing/parent/x"));
  EXPECT_EQ(r.list("/"), (std::vector<std::string>{"case", "deep"}));
  EXPECT_EQ(r.list("/case"), (std::vector<std::string>{"counts", "meta", "motion"}));
}

TEST(H5Io, TwoDimensionalDims) {
  const std::string path = scratch("dims.h5");
  std::vector<double> m(4 * 6);
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = static_cast<double>(i);
  std::vector<std::int64_t> k = {1, 2, 3, 4, 5, 6};
  {
    H5Writer w(path);
    w.write("/rao", m, {4, 6});
    w.write("/k", k, {3, 2});
    w.write("/empty", std::span<const double>{}, {0, 6});
    EXPECT_TRUE(contains(run_error([&] { w.write("/bad", m, {5, 6}); }), "/bad"));
  }
  H5Reader r(path);
  std::vector<std::size_t> dims;
  EXPECT_EQ(r.read_doubles("/rao", &dims), m);
  EXPECT_EQ(dims, (std::vector<std::size_t>{4, 6}));
  EXPECT_EQ(r.read_int64s("/k", &dims), k);
  EXPECT_EQ(dims, (std::vector<std::size_t>{3, 2}));
  EXPECT_TRUE(r.read_doubles("/empty", &dims).empty());
  EXPECT_EQ(dims, (std::vector<std::size_t>{0, 6}));
  EXPECT_EQ(r.read_doubles("/k"), (std::vector<double>{1, 2, 3, 4, 5, 6}));  // int -> double
  EXPECT_TRUE(contains(run_error([&] { r.read_int64s("/rao"); }), "not an integer dataset"));
}

TEST(H5Io, CompressedChunkedRoundTripIsSmaller) {
  const std::string plain = scratch("plain.h5");
  const std::string packed = scratch("packed.h5");
  const std::size_t rows = 50000, cols = 6;
  std::vector<double> data(rows * cols);
  for (std::size_t i = 0; i < data.size(); ++i)
    data[i] = std::sin(0.001 * static_cast<double>(i / cols)) * 0.25;
  std::vector<std::int64_t> ids(rows);
  for (std::size_t i = 0; i < rows; ++i) ids[i] = static_cast<std::int64_t>(i % 17);
  {
    H5Writer w(plain);
    w.write("/motion", data, {rows, cols});
  }
  {
    H5Writer w(packed);
    WriteOptions opt;
    opt.compress = true;
    opt.deflate_level = 6;
    w.write("/motion", data, {rows, cols}, opt);
    opt.chunk_rows = 1000;
    opt.shuffle = false;
    w.write("/ids", ids, {}, opt);
    WriteOptions chunk_only;
    chunk_only.chunk_rows = 7;  // chunked, not compressed, rows not a multiple of the chunk
    w.write("/chunked", std::span<const double>(data.data(), 100), {50, 2}, chunk_only);
    WriteOptions bad;
    bad.compress = true;
    bad.deflate_level = 11;
    EXPECT_TRUE(contains(run_error([&] {
                           w.write("/bad", data, {rows, cols}, bad);
                         }),
                         "deflate level 11"));
    w.close();
  }
  H5Reader r(packed);
  std::vector<std::size_t> dims;
  EXPECT_EQ(r.read_doubles("/motion", &dims), data);
  EXPECT_EQ(dims, (std::vector<std::size_t>{rows, cols}));
  EXPECT_EQ(r.read_int64s("/ids"), ids);
  EXPECT_EQ(r.read_doubles("/chunked"), std::vector<double>(data.begin(), data.begin() + 100));
  EXPECT_LT(fs::file_size(packed), fs::file_size(plain) / 2)
      << "plain " << fs::file_size(plain) << " packed " << fs::file_size(packed);
}

TEST(H5Io, MissingDatasetAndAttributeErrorsNameFileAndObject) {
  const std::string path = scratch("missing.h5");
  {
    H5Writer w(path);
    w.write("/a/x", std::vector<double>{1.0});
    w.set_attr("/a", "n", std::int64_t{1});
    EXPECT_TRUE(contains(run_error([&] { w.set_attr("/nowhere", "k", 1.0); }), "/nowhere"));
    const std::string dup = run_error([&] { w.write("/a/x", std::vector<double>{2.0}); });
    EXPECT_TRUE(contains(dup, path + ": /a/x: cannot create dataset")) << dup;
    EXPECT_TRUE(
        contains(run_error([&] { w.create_group("/a/x"); }), "/a/x: exists and is not a group"));
  }
  H5Reader r(path);
  EXPECT_EQ(run_error([&] { r.read_doubles("/a/y"); }), path + ": /a/y: no such dataset");
  EXPECT_EQ(run_error([&] { r.read_strings("/b/c"); }), path + ": /b/c: no such dataset");
  EXPECT_EQ(run_error([&] { r.read_int64s("a/z"); }), path + ": /a/z: no such dataset");
  EXPECT_EQ(run_error([&] { r.attr_double("/a", "hs_m"); }),
            path + ": /a attribute 'hs_m': no such attribute");
  EXPECT_EQ(run_error([&] { r.attr_string("/a", "n"); }),
            path + ": /a attribute 'n': is not a string");
  EXPECT_EQ(run_error([&] { r.list("/a/x"); }), path + ": /a/x: is not a group");
  EXPECT_EQ(run_error([&] { r.read_strings("/a/x"); }), path + ": /a/x: is not a string dataset");
}

TEST(H5Io, OpeningNonHdf5OrMissingFileThrows) {
  const std::string text = scratch("not_hdf5.h5");
  std::ofstream(text) << "time_s,heave_m\n0,1\n";
  EXPECT_EQ(run_error([&] { H5Reader r(text); }), text + ": not an HDF5 file");
  const std::string missing = scratch("absent.h5");
  const std::string msg = run_error([&] { H5Reader r(missing); });
  EXPECT_TRUE(contains(msg, missing)) << msg;
  EXPECT_TRUE(contains(msg, "No such file")) << msg;
  const std::string no_dir = scratch("no/such/dir/x.h5");
  const std::string create = run_error([&] { H5Writer w(no_dir); });
  EXPECT_TRUE(contains(create, no_dir + ": cannot create HDF5 file")) << create;
}

TEST(H5Io, NoHdf5ErrorStackPrintedInAnyThread) {
  const std::string path = scratch("quiet.h5");
  { H5Writer w(path); }
  testing::internal::CaptureStderr();
  std::thread t([&] {
    H5Reader r(path);
    EXPECT_THROW(r.read_doubles("/nothing"), RunError);
    EXPECT_THROW(r.attr_int("/", "nothing"), RunError);
    EXPECT_THROW(H5Writer w(scratch("no/dir/y.h5")), RunError);
  });
  t.join();
  EXPECT_THROW(H5Writer w(scratch("no/dir/z.h5")), RunError);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

TEST(H5Io, AtomicWriteThroughTempPath) {
  const std::string final_path = scratch("atomic.h5");
  fs::remove(final_path);
  {
    AtomicFile out(final_path);
    H5Writer w(out.temp_path());
    w.write("/x", std::vector<double>{1, 2, 3});
    w.close();
    EXPECT_FALSE(fs::exists(final_path));
    out.commit();
  }
  EXPECT_EQ(H5Reader(final_path).read_doubles("/x"), (std::vector<double>{1, 2, 3}));
  {  // abandoned: nothing left behind
    AtomicFile out(scratch("abandoned.h5"));
    H5Writer w(out.temp_path());
    w.write("/x", std::vector<double>{1});
  }
  EXPECT_FALSE(fs::exists(scratch("abandoned.h5")));
}

TEST(H5Io, ConcurrentWritersOnSeparateFiles) {
  // Thread-safe HDF5 serialises the calls; separate writers must not interfere.
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k) {
    threads.emplace_back([k] {
      const std::string path = scratch("thread" + std::to_string(k) + ".h5");
      H5Writer w(path);
      for (int i = 0; i < 20; ++i)
        w.write("/g/d" + std::to_string(i), std::vector<double>(100, k + 0.5 * i));
      w.set_attr("/g", "k", k);
      w.close();
    });
  }
  for (auto& t : threads) t.join();
  for (int k = 0; k < 4; ++k) {
    H5Reader r(scratch("thread" + std::to_string(k) + ".h5"));
    EXPECT_EQ(r.attr_int("/g", "k"), k);
    EXPECT_EQ(r.read_doubles("/g/d19")[99], k + 0.5 * 19);
    EXPECT_EQ(r.list("/g").size(), 20u);
  }
}

// /dev/full fails every write with ENOSPC: the error comes from close() with the OS reason and
// the file name, and the process still exits cleanly (HDF5 1.10 used to crash at exit after a
// close that failed half-way: the test binary then died after printing its results).
TEST(H5Io, DiskFullIsReportedByCloseWithTheOsReason) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  H5Writer w("/dev/full");
  w.write("/x", std::vector<double>(10000, 1.0));
  w.set_attr("/", "a", 1.0);
  const std::string msg = run_error([&] { w.close(); });
  EXPECT_TRUE(contains(msg, "/dev/full: cannot write HDF5 file: No space left on device")) << msg;
  EXPECT_THROW(w.write("/y", std::vector<double>{1.0}), RunError);  // closed, even after a failure
  // A writer destroyed without close() (an exception on the way) swallows the same error.
  EXPECT_NO_THROW({
    H5Writer d("/dev/full");
    d.write("/x", std::vector<double>(10, 1.0));
  });
}

// The seal (h5_io.hpp): its line is the documented form, checked here with an FNV-1a 64 of the
// bytes after the user block computed independently of atomic_file.cpp; the file still opens
// in HDF5 (the user block is reserved, not a prefix HDF5 does not know of); any one byte
// flipped, anywhere, and any truncation are found without HDF5 parsing the file.
TEST(H5Io, EveryFileIsSealedAndAnyDamageIsFoundBeforeHdf5ReadsIt) {
  const std::string path = scratch("sealed.h5");
  {
    H5Writer h5(path);
    const std::vector<double> v{1.0, 2.0, 3.0};
    h5.write("/g/x", v);
    h5.set_attr("/", "case_id", "0123456789abcdef");
    EXPECT_EQ(h5.written_checksum(), "");
    h5.close();
    // The checksum the run records comes from memory; it must be the file's as read back.
    EXPECT_EQ(h5.written_checksum(), file_checksum(path));
  }
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_GT(bytes.size(), 512u);
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::size_t i = 512; i < bytes.size(); ++i)
    h = (h ^ static_cast<unsigned char>(bytes[i])) * 0x100000001b3ULL;
  char line[128];
  std::snprintf(line, sizeof line, "dicamp-seal 1 fnv1a64:%016llx bytes:%zu\n",
                static_cast<unsigned long long>(h), bytes.size() - 512);
  EXPECT_EQ(std::string(bytes.data(), std::strlen(line)), line);
  EXPECT_EQ(bytes.compare(512, 4, "\x89HDF"), 0)
      << "the superblock follows the 512-byte user block";
  EXPECT_EQ(h5_seal_problem(path), "");
  EXPECT_EQ(H5Reader(path, H5Open::sealed).read_doubles("/g/x").size(), 3u);

  const std::string damaged = scratch("sealed_damaged.h5");
  auto write_bytes = [&](const std::string& b) {
    std::ofstream(damaged, std::ios::binary | std::ios::trunc) << b;
  };
  // Every byte of the seal line and a stride through the rest (each flip alone).
  std::size_t flips = 0;
  for (std::size_t i = 0; i < bytes.size(); i += (i < std::strlen(line) ? 1 : 97)) {
    std::string b = bytes;
    b[i] = static_cast<char>(b[i] ^ 0x01);
    write_bytes(b);
    EXPECT_NE(h5_seal_problem(damaged), "") << "byte " << i;
    ++flips;
  }
  EXPECT_GT(flips, 100u);
  std::string b = bytes;
  b[std::strlen(line) + 5] = 'x';  // inside the user block, after the line
  write_bytes(b);
  EXPECT_TRUE(contains(h5_seal_problem(damaged), "after the seal line"))
      << h5_seal_problem(damaged);
  write_bytes(bytes.substr(0, bytes.size() - 1));
  EXPECT_TRUE(contains(h5_seal_problem(damaged), "truncated or extended"));
  write_bytes(bytes.substr(0, 100));
  EXPECT_TRUE(contains(h5_seal_problem(damaged), "shorter than its seal"));
  write_bytes(bytes.substr(512));  // a plain HDF5 file: readable as trusted, refused as sealed
  EXPECT_TRUE(contains(h5_seal_problem(damaged), "no dicamp seal"));
  EXPECT_EQ(H5Reader(damaged).read_doubles("/g/x").size(), 3u);
  const std::string e = run_error([&] { H5Reader r(damaged, H5Open::sealed); });
  EXPECT_TRUE(contains(e, damaged + ": damaged or unsealed: no dicamp seal")) << e;
}
