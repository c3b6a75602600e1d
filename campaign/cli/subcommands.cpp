#include "campaign/cli/subcommands.hpp"

namespace dem::campaign {

const std::vector<Subcommand>& subcommands() {
    static const std::vector<Subcommand> table = {};
    return table;
}

}  // namespace dem::campaign
