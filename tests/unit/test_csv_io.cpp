#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "campaign/io/csv_io.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;
using dicamp::InputError;
using dicamp::RunError;
using namespace dicamp::campaign;

namespace {

std::string scratch_dir() {
  const fs::path dir = fs::path(DICAMP_TEST_TMP) / "csv_io";
  fs::create_directories(dir);
  return dir.string();
}

std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The InputError message read_numeric_csv(path) throws; fails the test if it does not throw.
std::string error_of(const std::string& path) {
  try {
    read_numeric_csv(path);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << path;
  return {};
}

}  // namespace

TEST(CsvRead, HeaderRowsCommentsBlankLinesAndLineNumbers) {
  const std::string path = write_text("ok.csv",
                                      "# motion record\n"
                                      "\n"
                                      " time_s , heave_m,roll_rad \n"
                                      "0, 0.5, -1e-3\n"
                                      "   # a comment inside the data\n"
                                      "\n"
                                      "0.1,+0.25,2.5E2\r\n"
                                      "0.2,-0,7\n");
  const CsvTable t = read_numeric_csv(path);
  EXPECT_EQ(t.path, path);
  ASSERT_EQ(t.header, (std::vector<std::string>{"time_s", "heave_m", "roll_rad"}));
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.rows[0], (std::vector<double>{0.0, 0.5, -1e-3}));
  EXPECT_EQ(t.rows[1], (std::vector<double>{0.1, 0.25, 250.0}));
  EXPECT_EQ(t.rows[2][2], 7.0);
  EXPECT_TRUE(std::signbit(t.rows[2][1]));
  EXPECT_EQ(t.row_line, (std::vector<int>{4, 7, 8}));
  EXPECT_EQ(t.column("heave_m"), 1);
  EXPECT_EQ(t.column("roll_rad"), 2);
  EXPECT_EQ(t.column("pitch_rad"), -1);
}

TEST(CsvRead, HeaderOnlyFileHasNoRows) {
  const CsvTable t = read_numeric_csv(write_text("header_only.csv", "a,b\n"));
  EXPECT_EQ(t.header.size(), 2u);
  EXPECT_TRUE(t.rows.empty());
}

TEST(CsvRead, NoTrailingNewlineAndBom) {
  const CsvTable t = read_numeric_csv(write_text("bom.csv", "\xEF\xBB\xBFx,y\n1,2"));
  EXPECT_EQ(t.header[0], "x");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][1], 2.0);
}

TEST(CsvRead, NotANumberNamesFileLineColumnAndValue) {
  std::string text = "time_s,heave_m\n";
  for (int i = 2; i <= 16; ++i) text += "0,1\n";
  text += "0.5,abc\n";  // line 17
  const std::string path = write_text("motion.csv", text);
  EXPECT_EQ(error_of(path), path + ":17: column 'heave_m' = 'abc': not a number");
}

TEST(CsvRead, RejectsTrailingGarbageNanInfAndEmptyFields) {
  const std::string h = "a,b\n";
  EXPECT_EQ(error_of(write_text("g1.csv", h + "1,2.5x\n")),
            scratch_dir() + "/g1.csv:2: column 'b' = '2.5x': not a number");
  EXPECT_EQ(error_of(write_text("g2.csv", h + "nan,1\n")),
            scratch_dir() + "/g2.csv:2: column 'a' = 'nan': not a finite number");
  EXPECT_EQ(error_of(write_text("g3.csv", h + "1,-inf\n")),
            scratch_dir() + "/g3.csv:2: column 'b' = '-inf': not a finite number");
  EXPECT_EQ(error_of(write_text("g4.csv", h + "1,\n")),
            scratch_dir() + "/g4.csv:2: column 'b' = '': not a number");
  EXPECT_EQ(error_of(write_text("g5.csv", h + "1e999,1\n")),
            scratch_dir() + "/g5.csv:2: column 'a' = '1e999': out of range for a double");
  EXPECT_NE(error_of(write_text("g6.csv", h + "1,0x10\n")).find("not a number"), std::string::npos);
  EXPECT_NE(error_of(write_text("g7.csv", h + "1,+-2\n")).find("not a number"), std::string::npos);
  EXPECT_NE(error_of(write_text("g8.csv", h + "1,2 # note\n")).find("not a number"),
            std::string::npos);
  EXPECT_NE(error_of(write_text("g9.csv", h + "1,1 000\n")).find("not a number"),
            std::string::npos);
}

TEST(CsvRead, WrongFieldCount) {
  std::string header = "c0";
  for (int i = 1; i < 14; ++i) header += ",c" + std::to_string(i);
  std::string text = "# RAO table\n" + header + "\n";
  for (int i = 3; i <= 8; ++i) text += "0,0,0,0,0,0,0,0,0,0,0,0,0,0\n";
  text += "1,2,3,4,5\n";  // line 9
  const std::string path = write_text("rao.csv", text);
  EXPECT_EQ(error_of(path), path + ":9: 5 fields, header has 14");
  EXPECT_EQ(error_of(write_text("one.csv", "a,b\n3\n")),
            scratch_dir() + "/one.csv:2: 1 field, header has 2");
}

TEST(CsvRead, MissingAndEmptyFiles) {
  const std::string missing = scratch_dir() + "/does_not_exist.csv";
  EXPECT_EQ(error_of(missing), "no such file: " + missing);
  const std::string empty = write_text("empty.csv", "");
  EXPECT_EQ(error_of(empty), empty + ":1: empty file (no header)");
  const std::string only_comments = write_text("comments.csv", "# nothing\n\n  \n#x\n");
  EXPECT_EQ(error_of(only_comments),
            only_comments + ":4: no header (only comments and blank lines)");
}

TEST(CsvRead, BadHeaders) {
  EXPECT_EQ(error_of(write_text("dup.csv", "# c\na,b,a\n")),
            scratch_dir() + "/dup.csv:2: duplicate column 'a'");
  EXPECT_EQ(error_of(write_text("noname.csv", "a,,b\n")),
            scratch_dir() + "/noname.csv:1: header column 2 has no name");
  EXPECT_EQ(error_of(write_text("nohdr.csv", "0,1\n2,3\n")),
            scratch_dir() + "/nohdr.csv:1: expected a header naming the columns, found numbers");
}

TEST(CsvWrite, RoundTripIsBitExact) {
  const std::string path = scratch_dir() + "/roundtrip.csv";
  fs::remove(path);  // scratch survives between runs
  const std::vector<double> tricky = {0.1,
                                      1.0 / 3.0,
                                      -2.5e-310,  // subnormal
                                      std::numeric_limits<double>::max(),
                                      std::numeric_limits<double>::lowest(),
                                      std::numeric_limits<double>::min(),
                                      -0.0,
                                      123456789012345678.0,
                                      9.80665};
  {
    CsvWriter w(path, {"t_s", "x_m", "y_m"}, {"s", "m", "m"}, {"written by test", "line two"});
    for (std::size_t i = 0; i < tricky.size(); ++i)
      w.row({static_cast<double>(i), tricky[i], -tricky[i]});
    EXPECT_FALSE(fs::exists(path)) << "visible before commit";
    EXPECT_EQ(w.rows_written(), tricky.size());
    w.commit();
  }
  const std::string text = slurp(path);
  EXPECT_EQ(
      text.rfind("# written by test\n# line two\n# units: s, m, m\nt_s,x_m,y_m\n0,0.1,-0.1\n", 0),
      0u)
      << text;
  const CsvTable t = read_numeric_csv(path);
  ASSERT_EQ(t.rows.size(), tricky.size());
  for (std::size_t i = 0; i < tricky.size(); ++i) {
    EXPECT_EQ(std::memcmp(&t.rows[i][1], &tricky[i], sizeof(double)), 0) << i;
    const double neg = -tricky[i];
    EXPECT_EQ(std::memcmp(&t.rows[i][2], &neg, sizeof(double)), 0) << i;
  }
}

TEST(CsvWrite, LargeFileSpanningBufferFlushes) {
  const std::string path = scratch_dir() + "/large.csv";
  CsvWriter w(path, {"i", "v"});
  for (int i = 0; i < 100000; ++i) w.row({double(i), i * 0.001});
  w.commit();
  const CsvTable t = read_numeric_csv(path);
  ASSERT_EQ(t.rows.size(), 100000u);
  EXPECT_EQ(t.rows[99999][1], 99999 * 0.001);
  EXPECT_EQ(t.row_line.back(), 100001);
}

TEST(CsvWrite, UncommittedWriterLeavesNothing) {
  const std::string path = scratch_dir() + "/abandoned.csv";
  fs::remove(path);
  {
    CsvWriter w(path, {"a"});
    w.row({1.0});
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST(CsvWrite, RejectsBadRowsAndNames) {
  const std::string path = scratch_dir() + "/bad.csv";
  CsvWriter w(path, {"a", "b"});
  EXPECT_THROW(w.row({1.0}), RunError);
  EXPECT_THROW(w.row({1.0, std::nan("")}), RunError);
  EXPECT_THROW(w.row({std::numeric_limits<double>::infinity(), 1.0}), RunError);
  EXPECT_THROW(CsvWriter(path, {"a,b"}), RunError);
  EXPECT_THROW(CsvWriter(path, {"a", "a"}), RunError);
  EXPECT_THROW(CsvWriter(path, {"#a"}), RunError);
  EXPECT_THROW(CsvWriter(path, {}), RunError);
  EXPECT_THROW(CsvWriter(path, {"a", "b"}, {"m"}), RunError);
  EXPECT_THROW(CsvWriter(scratch_dir() + "/no/dir/x.csv", {"a"}), RunError);
}

namespace {

// One column through the streaming reader, in blocks of `block`; its error message, if any.
std::vector<double> streamed(const std::string& path, const std::string& column, std::size_t block,
                             std::string* error = nullptr) {
  std::vector<double> out;
  const auto pick = [&](const std::vector<std::string>& header) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == column) return static_cast<int>(i);
    throw InputError("no column " + column);
  };
  try {
    read_csv_column_blocked(path, pick, block, [&](std::span<const double> b) {
      EXPECT_LE(b.size(), block);
      out.insert(out.end(), b.begin(), b.end());
    });
  } catch (const InputError& e) {
    if (error == nullptr) throw;
    *error = e.what();
  }
  return out;
}

}  // namespace

TEST(CsvStream, SameValuesAndMessagesAsTheWholeFileReader) {
  // BOM, comments, blank lines, CRLF, no final newline; lines longer than nothing special.
  std::string text = "\xEF\xBB\xBF# comment\n\ntime_s, load_n\r\n";
  for (int i = 0; i < 3000; ++i) text += std::to_string(i) + "," + std::to_string(0.5 * i) + "\r\n";
  text += "# trailing comment\n3000,7";
  const std::string path = write_text("stream.csv", text);
  const CsvTable t = read_numeric_csv(path);
  std::vector<double> want;
  for (const auto& row : t.rows) want.push_back(row[1]);
  for (std::size_t block : {1u, 7u, 1000u, 100000u})
    EXPECT_EQ(streamed(path, "load_n", block), want);
  // A line longer than the reader's 1 MiB chunk (a long comment) is carried across chunks.
  const std::string long_path =
      write_text("stream_long.csv", "# " + std::string(3u << 20, 'x') + "\na,b\n1,2\n3,4\n");
  EXPECT_EQ(streamed(long_path, "b", 10), (std::vector<double>{2, 4}));
  for (const char* bad : {"a,b\n1,2\n3,x\n", "a,b\n1,2\n3\n", "", "# only\n", "1,2\n"}) {
    const std::string p = write_text("stream_bad.csv", bad);
    std::string error;
    streamed(p, "b", 4, &error);
    EXPECT_EQ(error, error_of(p)) << bad;
  }
}
