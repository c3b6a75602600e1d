// `dustdem bench [--n-tot N] [--steps K] [--model NAME] [--threads T] [--v-col V]
// [--b-off2 B2]` (design.md §2, §6):
// time the engine's step loop on a real BPCA collision.

#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <iostream>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/engine_settings.hpp"
#include "campaign/json_reader.hpp"
#include "cli/args.hpp"
#include "io/result_json.hpp"
#include "engine/collision.hpp"
#include "engine/contact/contact_block.hpp"
#include "engine/core/errors.hpp"
#include "engine/setup/bpca.hpp"
#include "engine/setup/collision_setup.hpp"
#include "engine/simulation.hpp"

namespace dem::campaign {
namespace {

constexpr std::uint64_t bench_seed = 1;     ///< realization 0 of seed 1
constexpr double default_v_col = 10.0;      ///< [m s^-1]
constexpr double default_b_off2 = 0.0;      ///< head-on [1]
constexpr std::int64_t contact_check_every = 50;  ///< steps between first-contact checks [1]
/// The approach covers the initial gap of 0.5 r1 = 50 nm at 10 m/s in ~5 ns, i.e. a few
/// hundred steps of 19 ps (at 0.01 m/s, 260,000); far more than that means something is
/// wrong [1].
constexpr std::int64_t max_approach_steps = 2'000'000;
constexpr std::int64_t max_threads = 1024;
constexpr double progress_every_s = 10.0;  ///< [s]

const CommandSpec& bench_spec() {
    static const CommandSpec spec{
        "dustdem bench",
        "[--n-tot N] [--steps K] [--model NAME] [--threads T] [--v-col V] [--b-off2 B2]",
        "Times the engine on a real collision: the two BPCA aggregates of realization 0 of\n"
        "seed 1 (N/2 ice monomers each), set up at v_col = V (default 10 m/s) and B_off^2 =\n"
        "B2 (default 0, head-on), are stepped until the first target-projectile contact\n"
        "(checked every 50 steps); then K steps of the step loop alone are timed with a\n"
        "steady clock (set-up, the approach and the contact counting are not timed). Prints\n"
        "JSON {model, n_tot, v_col_m_s, b_off2, steps, threads,\n"
        "contacts_mean, candidates_mean, particle_steps_per_s, ns_per_contact_step, wall_s,\n"
        "phase_s, instruction_set}: contacts_mean is the mean number of live contacts after\n"
        "each timed step, candidates_mean that of neighbour-list pairs (every one is\n"
        "evaluated; those out of range add nothing), particle_steps_per_s =\n"
        "N K / wall_s, ns_per_contact_step = 1e9 wall_s / (contacts_mean K). phase_s splits\n"
        "the timed steps' wall time [s] by phase (engine/simulation.hpp, StepTimes):\n"
        "integrate (opening kick, drift), neighbor_search (rebuilds), contacts (every pair's\n"
        "JKR, drag and springs), gather (force sums, closing kick), events (contact\n"
        "creation and breaking kicks, ledger sums). instruction_set names what the engine\n"
        "was compiled for (built_for: the portable x86-64 baseline, or the build machine with\n"
        "-DDUSTDEM_NATIVE=ON) and which compilation of the vectorised contact loops this CPU\n"
        "runs (contact_kernel: x86-64-v4 = AVX-512, x86-64-v3 = AVX2; all give bitwise the\n"
        "same results). Faster collisions rebuild the neighbour list more often (every ~7\n"
        "steps at 100 m/s, against ~90 at 10 m/s) and clamp more springs: --v-col times that.",
        {},
        {
            {"n-tot", "N", "total monomers, even, >= 2 (default 20000)"},
            {"steps", "K", "timed steps, 1 .. 1000000000 (default 2000)"},
            {"model", "NAME", "contact model (default frictional_tvis0): " + model_preset_names()},
            {"threads", "T", "OpenMP threads, 0 .. 1024 (default 0 = OpenMP default)"},
            {"v-col", "V", "collision velocity [m/s], > 0 and <= sqrt(E/rho) = 2646 (default 10)"},
            {"b-off2", "B2", "squared impact parameter (b_off/b_max)^2 [1], in [0, 1] (default 0)"},
        }};
    return spec;
}

int bench_main(std::span<char*> args) {
    const std::optional<ParsedArgs> parsed = parse_unless_help(args, bench_spec());
    if (!parsed) return 0;
    Problems problems;
    std::int64_t n_tot = 20000;
    std::int64_t steps = 2000;
    std::int64_t threads = 0;
    std::string model = "frictional_tvis0";
    const auto max_n_tot = static_cast<std::int64_t>(2 * max_bpca_particles);
    problems.collect([&] {
        n_tot = parsed->integer("n-tot").value_or(n_tot);
        require(n_tot >= 2 && n_tot % 2 == 0 && n_tot <= max_n_tot, "n-tot",
                parsed->text("n-tot").value_or(""),
                "N_tot must be an even integer in [2, " + std::to_string(max_n_tot) + "]");
    });
    problems.collect([&] {
        steps = parsed->integer("steps").value_or(steps);
        require(steps >= 1 && steps <= 1'000'000'000, "steps", parsed->text("steps").value_or(""),
                "it must be an integer in [1, 1000000000]");
    });
    problems.collect([&] {
        threads = parsed->integer("threads").value_or(threads);
        require(threads >= 0 && threads <= max_threads, "threads",
                parsed->text("threads").value_or(""),
                "it must be an integer in [0, " + std::to_string(max_threads) +
                    "] (0 = OpenMP default)");
    });
    double v_col = default_v_col;
    double b_off2 = default_b_off2;
    problems.collect([&] {
        v_col = parsed->number("v-col").value_or(v_col);
        const double v_max = max_v_col_m_s(SimulationConfig{}.material);
        require(std::isfinite(v_col) && v_col > 0.0 && v_col <= v_max, "v-col",
                parsed->text("v-col").value_or(""),
                "v_col must be > 0 and <= " + json_number_text(v_max) +
                    " m/s, the sound speed sqrt(E/rho) of ice");
    });
    problems.collect([&] {
        b_off2 = parsed->number("b-off2").value_or(b_off2);
        require(std::isfinite(b_off2) && b_off2 >= 0.0 && b_off2 <= 1.0, "b-off2",
                parsed->text("b-off2").value_or(""), "B_off^2 must lie in [0, 1]");
    });
    model = parsed->text("model").value_or(model);
    const ModelPreset* preset = find_model_preset(model);
    problems.collect([&] {
        require(preset != nullptr, "model", model, "use one of " + model_preset_names());
    });
    problems.throw_if_any();

    SimulationConfig config;
    config.tangential = TangentialModes::from_friction(preset->friction);
    config.viscoelastic_time = preset->t_vis_ps * 1e-12;  // ps → s
    config.threads = static_cast<int>(threads);
    const MaterialConstants constants = MaterialConstants::from(config.material);
    const auto n_tar = static_cast<std::size_t>(n_tot / 2);
    const auto n_pro = static_cast<std::size_t>(n_tot) - n_tar;
    const RealizationAggregates aggregates =
        realization_aggregates(n_tar, n_pro, bench_seed, 0, constants);
    CollisionParams params;
    params.v_col = v_col;
    params.b_off2 = b_off2;
    params.target_rotation = aggregates.rotations.target;
    params.projectile_rotation = aggregates.rotations.projectile;
    CollisionSetup setup = setup_collision(aggregates.target, aggregates.projectile, constants,
                                           params);
    InitialState state;
    state.position = std::move(setup.positions);
    state.velocity = std::move(setup.velocities);
    Simulation sim(config, std::move(state));

    const auto touched = [n_tar](const Simulation& s) { return aggregates_touch(s, n_tar); };
    if (!sim.run_until(touched, contact_check_every, max_approach_steps)) {
        throw SimulationError("no target-projectile contact after " +
                              std::to_string(sim.step_count()) + " steps (t = " +
                              std::to_string(sim.time() * 1e9) + " ns)");
    }

    using Clock = std::chrono::steady_clock;
    const StepTimes times_before = sim.step_times();
    Clock::duration stepping{};
    double contacts_sum = 0.0;
    double candidates_sum = 0.0;
    Clock::time_point last_report = Clock::now();
    std::int64_t last_report_step = 0;
    for (std::int64_t k = 0; k < steps; ++k) {
        const Clock::time_point before = Clock::now();
        sim.step();
        stepping += Clock::now() - before;
        contacts_sum += static_cast<double>(sim.live_contact_count());
        candidates_sum += static_cast<double>(sim.contacts().size());
        if (k % 50 == 49) {
            const Clock::time_point now = Clock::now();
            const double since = std::chrono::duration<double>(now - last_report).count();
            if (since >= progress_every_s) {
                std::cerr << "bench: step " << k + 1 << " / " << steps << ", "
                          << static_cast<double>(k + 1 - last_report_step) / since
                          << " steps/s\n";
                last_report = now;
                last_report_step = k + 1;
            }
        }
    }
    const double wall_s = std::chrono::duration<double>(stepping).count();
    const double contacts_mean = contacts_sum / static_cast<double>(steps);
    const double k_steps = static_cast<double>(steps);

    nlohmann::ordered_json j;
    j["model"] = model;
    j["n_tot"] = n_tot;
    j["v_col_m_s"] = v_col;
    j["b_off2"] = b_off2;
    j["steps"] = steps;
    j["threads"] = sim.threads();
    j["contacts_mean"] = contacts_mean;
    j["candidates_mean"] = candidates_sum / k_steps;
    j["particle_steps_per_s"] = static_cast<double>(n_tot) * k_steps / wall_s;
    j["ns_per_contact_step"] = contacts_mean > 0.0 ? 1e9 * wall_s / (contacts_mean * k_steps) : 0.0;
    j["wall_s"] = wall_s;
    const StepTimes& times = sim.step_times();
    j["phase_s"] = {{"integrate", times.integrate - times_before.integrate},
                    {"neighbor_search", times.neighbor_search - times_before.neighbor_search},
                    {"contacts", times.contacts - times_before.contacts},
                    {"gather", times.gather - times_before.gather},
                    {"events", times.events - times_before.events}};
    const InstructionSet isa = instruction_set();
    j["instruction_set"] = {{"built_for", isa.built_for}, {"contact_kernel", isa.contact_kernel}};
    std::cout << json_text(j) << std::flush;
    return 0;
}

}  // namespace

int run_bench(std::span<char*> args) {
    return run_guarded(bench_spec().name, [&] { return bench_main(args); });
}

}  // namespace dem::campaign
