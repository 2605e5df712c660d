// Which results post reads: the campaign's done rows checked against their files (with a
// store, one folder or the folders of its shards), or every sealed cases/**/*.h5 (without).
#include "campaign/post/post_cases.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include "campaign/io/atomic_file.hpp"
#include "campaign/io/campaign_store.hpp"
#include "campaign/io/h5_io.hpp"
#include "campaign/io/result_schema.hpp"
#include "campaign/plan/campaign_plan.hpp"
#include "core/error.hpp"

namespace fs = std::filesystem;

namespace dicamp::campaign {
namespace {

using namespace result_schema;

// The store's done row checked against its file: size first (cheap), then the checksum (one
// read of the file, FNV-1a at ~1 GB/s); "" when it holds, else why not.
std::string verify_result(const std::string& file, const CaseRow& row) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return "missing";
  const auto size = fs::file_size(file, ec);
  if (ec) return "cannot read its size: " + ec.message();
  if (row.result_bytes >= 0 && static_cast<std::int64_t>(size) != row.result_bytes)
    return std::to_string(size) + " bytes, the store recorded " + std::to_string(row.result_bytes) +
           " (truncated or changed)";
  if (row.checksum.empty()) return "";
  std::string sum;
  try {
    sum = file_checksum(file);
  } catch (const std::exception& e) {
    return std::string("cannot be read: ") + e.what();
  }
  if (sum != row.checksum)
    return "checksum " + sum + " differs from the store's " + row.checksum + " (damaged)";
  return "";
}

// The campaign as it now stands: planned from its file (the store's record unless given).
CampaignPlan current_plan(const std::string& dir, const CampaignStore& store,
                          const PostOptions& opt) {
  const std::string path = opt.campaign_path.empty() ? store.campaign_path() : opt.campaign_path;
  if (path.empty())
    throw InputError(dir + ": the store records no campaign file: give --campaign FILE");
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw InputError(dir + ": the campaign file " + path +
                     (opt.campaign_path.empty()
                          ? " (recorded in the store) is not there: give --campaign FILE"
                          : ": no such file"));
  return plan_campaign(path);
}

// The campaign's done rows from one folder, or from the folders of its shards together
// (`dicamp run --shard I/N` into one folder each): each must hold the same campaign (name and
// seed, so the same case ids), no case may be in two of them, and each shard at most once.
std::vector<CaseFile> cases_from_store(const std::vector<std::string>& dirs, const PostOptions& opt,
                                       PostResult& res) {
  const std::string& dir = dirs.front();
  const CampaignStore store(dir, StoreAccess::read_only);
  res.campaign = store.campaign_name();
  const CampaignPlan plan = current_plan(dir, store, opt);
  res.campaign_path = plan.path;
  res.campaign_hash = plan.config_hash;
  res.weights_from_plan = true;
  res.cycles_per_year = plan.cycles_per_year;
  res.design_life_cycles = plan.design_life_cycles;
  struct Row {
    CaseRow row;
    std::string dir;
  };
  std::map<std::string, Row> rows;
  std::map<std::string, std::string> shards;  // shard -> folder
  for (const std::string& d : dirs) {
    if (!CampaignStore::exists(d))
      throw InputError(d + ": no campaign.sqlite: not a campaign output folder");
    const CampaignStore s(d, StoreAccess::read_only);
    if (s.campaign_name() != res.campaign || s.campaign_seed() != store.campaign_seed())
      throw InputError(d + ": holds campaign '" + s.campaign_name() + "' (seed " +
                       std::to_string(s.campaign_seed()) + "), " + dir + " holds '" + res.campaign +
                       "' (seed " + std::to_string(store.campaign_seed()) +
                       "): post reads the folders of one campaign only");
    if (dirs.size() > 1) {
      const std::string sh = s.shard().empty() ? "the whole campaign" : "shard " + s.shard();
      if (auto [it, fresh] = shards.emplace(sh, d); !fresh)
        throw InputError(d + " and " + it->second + " both hold " + sh + ": give each folder once");
    }
    for (CaseRow& r : s.cases()) {
      const auto it = rows.find(r.id);
      if (it == rows.end()) {
        const std::string id = r.id;
        rows.emplace(id, Row{std::move(r), d});
        continue;
      }
      // The same case in two folders: the shards overlap (a whole run beside one of its
      // shards, or two partitions), and which result counts would be a guess.
      if (it->second.row.status != "pending" || r.status != "pending")
        throw InputError("case " + r.id + " is in both " + it->second.dir + " and " + d +
                         ": the folders' shards overlap (each case must come from one folder)");
    }
  }
  const auto v0 = std::chrono::steady_clock::now();
  std::vector<CaseFile> out;
  std::set<std::string> planned;
  for (const PlannedCase& pc : plan.cases) {
    planned.insert(pc.id);
    ++res.cases_total;
    res.weight_total += pc.weight;
    const auto it = rows.find(pc.id);
    if (it == rows.end() ||
        (it->second.row.status != "done" && it->second.row.status != "failed")) {
      ++res.pending;
      continue;
    }
    const CaseRow& r = it->second.row;
    if (r.status == "failed") {
      res.failed.push_back({r.id, r.termination, r.error});
      continue;
    }
    const std::string file = (fs::path(it->second.dir) / r.result_file).string();
    if (const std::string why = verify_result(file, r); !why.empty()) {
      res.excluded.push_back({r.id, file, why, pc.weight});
      continue;
    }
    out.push_back({r.id, file, pc.weight, pc.exposure_s_per_cycle});
  }
  for (const auto& [id, r] : rows)
    if (r.row.status == "done" && !planned.count(id)) ++res.not_in_campaign;
  res.verify_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - v0).count();
  return out;
}

// Without a store: every cases/*.h5, with the weights and exposure written into it. No store
// records their checksums, so each must carry an intact seal (h5_io.hpp) before HDF5 reads it;
// one that does not is excluded like a damaged result, its weight unknown (NaN).
std::vector<CaseFile> cases_from_files(const std::string& dir, PostResult& res) {
  std::vector<CaseFile> listed, out;
  std::error_code ec;
  // cases/ab/<id>.h5, and cases/<id>.h5 of folders written before the subfolders.
  for (auto it = fs::recursive_directory_iterator(fs::path(dir) / kCasesFolder, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::path& p = it->path();
    const std::string name = p.filename().string();
    if (!it->is_regular_file() || p.extension() != kExtension ||
        name.find(".tmp-") != std::string::npos)
      continue;
    listed.push_back({p.stem().string(), p.string(), -1.0, -1.0});
  }
  std::sort(listed.begin(), listed.end(), [](const CaseFile& a, const CaseFile& b) {
    return a.id != b.id ? a.id < b.id : a.file < b.file;
  });
  // One case in two files (a flat cases/<id>.h5 of an older dicamp beside cases/<ab>/<id>.h5):
  // counting both would double its weight, and which one is right is a guess.
  for (std::size_t i = 1; i < listed.size(); ++i)
    if (listed[i].id == listed[i - 1].id)
      throw InputError(dir + ": case " + listed[i].id + " has two result files, " +
                       listed[i - 1].file + " and " + listed[i].file +
                       ": remove the one that does not belong");
  res.cases_total = listed.size();
  const auto v0 = std::chrono::steady_clock::now();
  for (CaseFile& f : listed) {
    if (const std::string why = h5_seal_problem(f.file); !why.empty())
      res.excluded.push_back({f.id, f.file, why, std::numeric_limits<double>::quiet_NaN()});
    else
      out.push_back(std::move(f));
  }
  res.verify_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - v0).count();
  return out;
}

}  // namespace

std::vector<CaseFile> list_cases(const std::string& dir, const PostOptions& opt, PostResult& res) {
  std::vector<std::string> dirs{dir};
  dirs.insert(dirs.end(), opt.more_dirs.begin(), opt.more_dirs.end());
  if (dirs.size() > 1 && !CampaignStore::exists(dir))
    throw InputError(
        dir + ": no campaign.sqlite: several folders are read together through their stores");
  return CampaignStore::exists(dir) ? cases_from_store(dirs, opt, res) : cases_from_files(dir, res);
}

}  // namespace dicamp::campaign
