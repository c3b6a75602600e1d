// `--help` of aggregate, collide and bench: exit 0 and every flag of design.md §2 listed.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/cli/cli_runner.hpp"

namespace dem::cli_test {
namespace {

class Help : public CliTest {};

void expect_flags(const CommandResult& r, const std::vector<std::string>& flags) {
    EXPECT_EQ(r.exit_code, 0) << r.err;
    for (const auto& flag : flags) EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
    EXPECT_NE(r.out.find("--help"), std::string::npos);
}

TEST_F(Help, Aggregate) {
    expect_flags(dustdem("aggregate --help"), {"--n N", "--seed S", "--out FILE", ".h5", ".xyz",
                                               ".data"});
}

TEST_F(Help, Collide) {
    expect_flags(dustdem("collide --help"),
                 {"--config", "--model", "--friction", "--t-vis-ps", "--v-col", "--b-off2",
                  "--n-tot", "--seed", "--threads", "--out", "--snapshots",
                  "--snapshot-every-us", "frictional_tvis0", "frictional_tvis6",
                  "frictionless_tvis0", "frictionless_tvis6"});
}

TEST_F(Help, Bench) {
    expect_flags(dustdem("bench --help"), {"--n-tot", "--steps", "--model", "--threads"});
}

TEST_F(Help, TopLevelListsTheCommands) {
    const auto r = dustdem("--help");
    EXPECT_EQ(r.exit_code, 0);
    for (const char* name : {"aggregate", "collide", "bench"}) {
        EXPECT_NE(r.out.find(name), std::string::npos) << name;
    }
}

}  // namespace
}  // namespace dem::cli_test
