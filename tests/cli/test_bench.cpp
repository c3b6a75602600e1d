// `dustdem bench`: the JSON of design.md §2 on a small collision, and bad flags.

#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.hpp"

namespace dem::cli_test {
namespace {

class Bench : public CliTest {};

TEST_F(Bench, PrintsTimingsOfASmallCollision) {
    const auto r = dustdem("bench --n-tot 200 --steps 30 --threads 1 --model frictionless_tvis0");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::ordered_json::parse(r.out);
    for (const char* key : {"n_tot", "steps", "threads", "contacts_mean", "particle_steps_per_s",
                            "ns_per_contact_step", "wall_s"}) {
        EXPECT_TRUE(j.contains(key)) << key;
    }
    EXPECT_EQ(j["n_tot"].get<int>(), 200);
    EXPECT_EQ(j["steps"].get<int>(), 30);
    EXPECT_EQ(j["threads"].get<int>(), 1);
    // Two trees of 99 bonds each plus at least the first target–projectile contact.
    EXPECT_GE(j["contacts_mean"].get<double>(), 198.0);
    const double wall = j["wall_s"].get<double>();
    ASSERT_GT(wall, 0.0);
    EXPECT_NEAR(j["particle_steps_per_s"].get<double>(), 200.0 * 30.0 / wall,
                1e-9 * 200.0 * 30.0 / wall);
    EXPECT_NEAR(j["ns_per_contact_step"].get<double>(),
                1e9 * wall / (j["contacts_mean"].get<double>() * 30.0), 1e-6);
    EXPECT_TRUE(files().empty());
}

TEST_F(Bench, PhaseTimesSplitTheTimedSteps) {
    const auto r = dustdem("bench --n-tot 200 --steps 30 --threads 1 --model frictional_tvis0");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::ordered_json::parse(r.out);
    ASSERT_TRUE(j.contains("phase_s")) << r.out;
    double sum = 0.0;
    for (const char* phase : {"integrate", "neighbor_search", "contacts", "gather", "events"}) {
        ASSERT_TRUE(j["phase_s"].contains(phase)) << phase;
        const double t = j["phase_s"][phase].get<double>();
        EXPECT_GE(t, 0.0) << phase;
        sum += t;
    }
    // The phases are timed inside step(), the wall time around it: the sum cannot exceed it
    // (1 µs of slack for clock rounding), and the untimed gaps between phases are a few
    // instructions, so even on a loaded machine the sum is well over half of it.
    const double wall = j["wall_s"].get<double>();
    EXPECT_LE(sum, wall + 1e-6);
    EXPECT_GE(sum, 0.5 * wall);
    EXPECT_GT(j["phase_s"]["contacts"].get<double>(), 0.0);
}

TEST_F(Bench, TimesTheCollisionAtTheGivenVelocityAndImpactParameter) {
    const auto r = dustdem("bench --n-tot 200 --steps 30 --threads 1 --v-col 40 --b-off2 0.5");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::ordered_json::parse(r.out);
    EXPECT_EQ(j["v_col_m_s"].get<double>(), 40.0);
    EXPECT_EQ(j["b_off2"].get<double>(), 0.5);
    const auto defaults = nlohmann::ordered_json::parse(
        dustdem("bench --n-tot 200 --steps 30 --threads 1").out);
    EXPECT_EQ(defaults["v_col_m_s"].get<double>(), 10.0);
    EXPECT_EQ(defaults["b_off2"].get<double>(), 0.0);
}

TEST_F(Bench, BadFlagsAreExit2) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"--steps 0", "--steps = 0"},
        {"--n-tot 7", "--n-tot = 7"},
        {"--model nope", "--model = nope"},
        {"--threads 2000", "--threads = 2000"},
        {"--v-col 0", "--v-col = 0"},
        {"--v-col 3000", "--v-col = 3000"},
        {"--b-off2 1.5", "--b-off2 = 1.5"},
    };
    for (const auto& [args, message] : cases) {
        const auto r = dustdem("bench " + args);
        EXPECT_EQ(r.exit_code, 2) << args;
        EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    }
}

}  // namespace
}  // namespace dem::cli_test
