// `dicamp compare A B -o dir`: two post-processed campaigns side by side (campaign/post/
// post_compare.hpp).
#include <boost/program_options.hpp>
#include <cstdio>

#include "campaign/cli/cli.hpp"
#include "campaign/post/post_compare.hpp"
#include "core/error.hpp"

namespace po = boost::program_options;

namespace dicamp::campaign {

int cmd_compare(const std::vector<std::string>& args) {
  po::options_description opts(
      "dicamp compare: two post-processed campaigns side by side (before and after a design "
      "change):\n"
      "damage and life per hotspot with the ratio B / A, the polar peaks per sea state and "
      "heading,\n"
      "and the envelope cells whose verdict changed, as CSV tables and compare.html in dir. "
      "Each set's\n"
      "post.h5 is read with its seal checked.\n\n"
      "usage: dicamp compare A B -o dir   (A, B: campaign folders after `dicamp post`, or their "
      "post/ sets)\n\noptions");
  opts.add_options()("help,h", "this help")("a", po::value<std::string>(), "first folder (A)")(
      "more", po::value<std::vector<std::string>>(), "second folder (B)")(
      "out,o", po::value<std::string>(), "folder for the comparison's files");
  const auto parsed = parse_subcommand(opts, args, "a", "two folders A and B", "compare", "more");
  if (!parsed) return kExitOk;
  const po::variables_map& vm = *parsed;
  if (!vm.count("more") || vm["more"].as<std::vector<std::string>>().size() != 1)
    throw InputError("two folders A and B are required (see `dicamp compare --help`)");
  if (!vm.count("out")) throw InputError("-o dir is required (see `dicamp compare --help`)");
  const PostSummary a = read_post_summary(vm["a"].as<std::string>());
  const PostSummary b = read_post_summary(vm["more"].as<std::vector<std::string>>().front());
  const Comparison c = compare_posts(a, b);
  for (const auto& row : c.damage.rows)
    std::printf("%-24s damage %s -> %s (B / A %s), life %s -> %s years\n", row[0].c_str(),
                row[3].c_str(), row[4].c_str(), row[5].c_str(), row[6].c_str(), row[7].c_str());
  for (const auto& [name, t] : c.envelopes)
    std::printf("envelope %s: %zu cells changed verdict\n", name.c_str(), t.rows.size());
  for (const auto& n : c.notes) std::printf("note: %s\n", n.c_str());
  const auto written = write_comparison(vm["out"].as<std::string>(), a, b, c);
  std::printf("wrote %zu files in %s\n", written.size(), vm["out"].as<std::string>().c_str());
  return kExitOk;
}

}  // namespace dicamp::campaign
