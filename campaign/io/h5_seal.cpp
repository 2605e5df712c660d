// The seal of every file H5Writer writes: a 512-byte user block that records the FNV-1a 64 and
// the length of the rest of the file, so a reader tells a whole file from a damaged one.
#include <cstdio>
#include <cstring>
#include <exception>

#include "campaign/io/atomic_file.hpp"
#include "campaign/io/h5_io.hpp"
#include "campaign/io/h5_support.hpp"

namespace dicamp::campaign {
namespace h5_detail {

constexpr const char* kSealFormat = "dicamp-seal 1 fnv1a64:%016llx bytes:%llu\n";

// The user block that seals `image`. HDF5 reserves the block (H5Pset_userblock) but leaves it
// out of the file image it returns, so the block is written before the image.
std::vector<char> seal_of(const std::vector<char>& image) {
  std::vector<char> block(kSealBytes, '\0');
  const std::uint64_t h = fnv1a64(std::string_view(image.data(), image.size()));
  std::snprintf(block.data(), kSealBytes, kSealFormat, static_cast<unsigned long long>(h),
                static_cast<unsigned long long>(image.size()));
  return block;
}

}  // namespace h5_detail

using namespace h5_detail;

std::string h5_seal_problem(const std::string& path) {
  // One read of the file in blocks: the user block kept, the rest only hashed.
  std::string block;
  std::uint64_t body = 0, hash = fnv1a64({});
  try {
    read_file_blocks(path, "for its seal", [&](std::string_view b) {
      if (block.size() < kSealBytes) {
        const std::size_t take = std::min(b.size(), kSealBytes - block.size());
        block.append(b.substr(0, take));
        b.remove_prefix(take);
      }
      hash = fnv1a64(b, hash);
      body += b.size();
    });
  } catch (const std::exception& e) {
    return e.what();
  }
  if (block.size() < kSealBytes)
    return std::to_string(block.size()) + " bytes, shorter than its seal";
  unsigned long long h = 0, n = 0;
  const std::string head(block.data(), ::strnlen(block.data(), kSealBytes));
  char again[kSealBytes] = {};
  // Parsed, then printed again and compared: scanf alone accepts other whitespace and signs.
  if (std::sscanf(head.c_str(), "dicamp-seal 1 fnv1a64:%16llx bytes:%llu", &h, &n) != 2 ||
      std::snprintf(again, sizeof again, kSealFormat, h, n) <= 0 || head != again)
    return "no dicamp seal in its first 512 bytes (not written by dicamp, written before seals, or "
           "damaged there)";
  if (n != body)
    return std::to_string(body) + " bytes after the seal, which records " + std::to_string(n) +
           " (truncated or extended)";
  if (hash != h) return "its bytes fail the seal's checksum (damaged)";
  for (std::size_t i = head.size(); i < kSealBytes; ++i)
    if (block[i] != '\0') return "bytes after the seal line in its user block (damaged)";
  return {};
}

}  // namespace dicamp::campaign
