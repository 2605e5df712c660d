#include "campaign/cli.hpp"
namespace dicamp::campaign {
int cmd_seaway(const std::vector<std::string>&) { return kExitRunFailure; }
}
