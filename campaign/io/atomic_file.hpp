// "Nothing half-written": every file dicamp produces is written to a temporary file next to its
// final path and renamed onto it only once complete, so a crash, a full disk or a killed job
// leaves either the old file or the new one, never a truncated mix.
//
//   AtomicFile out("results/case_0007.h5");      // creates results/case_0007.h5.tmp-<pid>-<n>
//   H5Writer h5(out.temp_path()); ...; h5.close();  // or out.write(bytes) for text
//   out.commit();                                  // fsync temp, rename onto final, fsync dir
//
// If commit() is never reached (exception, early return) the destructor removes the temporary.
// The rename is atomic only within one file system, which holds because the temporary lives in
// the final path's directory.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace dicamp::campaign {

class AtomicFile {
 public:
  // Creates the empty temporary file `<final_path>.tmp-<pid>-<counter>` (O_EXCL, mode 0666 less
  // umask). Throws RunError naming the temporary path when it cannot be created (missing or
  // unwritable directory).
  explicit AtomicFile(std::string final_path);
  ~AtomicFile();  // removes the temporary unless committed; never throws

  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  AtomicFile(AtomicFile&& other) noexcept;
  AtomicFile& operator=(AtomicFile&& other) = delete;

  const std::string& final_path() const { return final_path_; }
  const std::string& temp_path() const { return temp_path_; }
  bool committed() const { return committed_; }

  // Appends bytes to the temporary through the descriptor opened by the constructor. Do not mix
  // with a library (HDF5) that writes the temporary by path. Throws RunError (e.g. ENOSPC).
  void write(std::string_view bytes);

  // fsync the temporary (reopened by path, so it also covers bytes written by other code),
  // rename it onto final_path(), fsync the directory. Throws RunError; after a failure the
  // temporary is still removed by the destructor. Calling it twice throws.
  // DirectorySync::skip leaves the rename's durability to the caller: a campaign result,
  // whose store row is checked against the file on every resume (a rename lost to a power
  // failure is a missing file there, and the case runs again), so one fsync per case of the
  // shared folder is saved (README "Durability").
  enum class DirectorySync { sync, skip };
  void commit(DirectorySync sync = DirectorySync::sync);

 private:
  void close_fd() noexcept;

  std::string final_path_;
  std::string temp_path_;
  int fd_ = -1;
  bool committed_ = false;
};

// Writes `content` to `path` through an AtomicFile. Throws RunError.
void write_file_atomically(const std::string& path, std::string_view content);

// Reads a whole user-supplied input file (config, CSV). Throws InputError "no such file: path"
// when it does not exist and "path: cannot read: <reason>" otherwise (directory, permissions).
std::string read_input_file(const std::string& path);

// Checksum used to detect truncated or corrupted case files: 64-bit FNV-1a over every byte of
// the file (offset basis 0xcbf29ce484222325, prime 0x100000001b3), returned as
// "fnv1a64:<16 lower-case hex digits>" so the algorithm is self-describing in stored records.
// Not cryptographic: it detects accidents, not tampering. Throws RunError if unreadable.
std::string file_checksum(const std::string& path);

// The bytes of `path` in order, in blocks of at most 1 MB (memory stays at one block whatever
// the file's size). RunError "cannot read <path> <what>: <reason>".
void read_file_blocks(const std::string& path, const std::string& what,
                      const std::function<void(std::string_view)>& on_block);

// The same checksum of an in-memory buffer: bytes_checksum(contents of p) == file_checksum(p).
std::string bytes_checksum(std::string_view bytes);

// "fnv1a64:<16 hex>" of a raw FNV-1a 64 value (the form file_checksum returns).
std::string format_checksum(std::uint64_t h);

// Raw FNV-1a 64; pass the previous result as `state` to continue over a further buffer.
std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t state = 0xcbf29ce484222325ULL);

}  // namespace dicamp::campaign
