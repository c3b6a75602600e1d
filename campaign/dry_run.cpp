#include "campaign/dry_run.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign/scheduler.hpp"
#include "campaign/worker.hpp"
#include "io/store.hpp"
#include "engine/collision.hpp"
#include "engine/setup/collision_setup.hpp"
#include "engine/simulation.hpp"

namespace dem::campaign {
namespace {

using Clock = std::chrono::steady_clock;

/// What the calibration run of one model measured.
struct Calibration {
    std::int64_t task = 0;  ///< the model's first task in schedule order
    double v_col = 0.0;     ///< its v_col [m s^-1]
    double b_off2 = 0.0;    ///< its B_off² [1]
    double build_s = 0.0;   ///< building (or fetching) the model's aggregates [s]
    double run_s = 0.0;     ///< the timed steps [s]
    double s_per_step = 0.0;
    int threads = 1;
};

/// The first task of each model in schedule order (the slowest: lowest v_col, highest
/// B_off²), by model index.
std::vector<std::int64_t> first_task_per_model(const CampaignConfig& config) {
    const TaskGrid grid = config.grid();
    std::vector<std::int64_t> first(static_cast<std::size_t>(grid.n_models), -1);
    for (const std::int64_t task : schedule_order(config)) {
        auto& slot = first[static_cast<std::size_t>(grid.unflatten(task).model)];
        if (slot < 0) slot = task;
    }
    return first;
}

/// Calibration of `task` at the config's N_tot: `calibration_steps` steps timed from the
/// first target–projectile contact on.
Calibration calibrate(const CampaignConfig& config, AggregateCache& cache, std::int64_t task,
                      std::int64_t calibration_steps) {
    Calibration out;
    out.task = task;
    const auto build_start = Clock::now();
    const TaskIndex index = config.grid().unflatten(task);
    const CollisionConfig cc = collision_config(config, index);
    out.v_col = cc.v_col;
    out.b_off2 = cc.b_off2;
    const ModelConfig& model = config.models[static_cast<std::size_t>(index.model)];
    const RealizationAggregates& aggregates = cache.get(index.realization, model);
    out.build_s = std::chrono::duration<double>(Clock::now() - build_start).count();

    const MaterialConstants constants = MaterialConstants::from(cc.simulation.material);
    CollisionParams params;
    params.v_col = cc.v_col;
    params.b_off2 = cc.b_off2;
    params.target_rotation = aggregates.rotations.target;
    params.projectile_rotation = aggregates.rotations.projectile;
    CollisionSetup setup =
        setup_collision(aggregates.target, aggregates.projectile, constants, params);
    InitialState state;
    state.position = std::move(setup.positions);
    state.velocity = std::move(setup.velocities);
    Simulation simulation(cc.simulation, std::move(state));
    // Time the steps after the first target–projectile contact, when the contacts of the
    // collision start to add to the cost (the approach over the 0.5 r1 gap is short).
    const auto n_tar = static_cast<std::uint32_t>(model.target.n);
    const auto touching = [n_tar](const Simulation& sim) { return aggregates_touch(sim, n_tar); };
    constexpr std::int64_t max_approach_steps = 100'000;
    (void)simulation.run_until(touching, 50, max_approach_steps);
    const auto run_start = Clock::now();
    simulation.run(calibration_steps);
    out.run_s = std::chrono::duration<double>(Clock::now() - run_start).count();
    out.s_per_step = out.run_s / static_cast<double>(calibration_steps);
    out.threads = simulation.threads();
    return out;
}

}  // namespace

void dry_run(const CampaignConfig& config, const std::string& file, bool file_exists,
             std::int64_t calibration_steps, int ranks) {
    const TaskGrid grid = config.grid();
    std::vector<TaskStatus> status(static_cast<std::size_t>(grid.n_tasks()), TaskStatus::Pending);
    std::vector<std::int32_t> attempts(status.size(), 0);
    if (file_exists) {
        const CampaignStore store =
            CampaignStore::open(file, MPI_COMM_SELF, CampaignStore::Mode::ReadOnly);
        status = store.read_status();
        attempts = store.read_attempts();
    }
    std::int64_t done = 0, failed = 0, to_run = 0;
    std::vector<bool> left(status.size(), false);  // the tasks still to run
    for (std::size_t t = 0; t < status.size(); ++t) {
        done += status[t] == TaskStatus::Done;
        failed += status[t] == TaskStatus::Failed;
        const bool spent = status[t] == TaskStatus::Failed && attempts[t] >= config.max_attempts;
        left[t] = status[t] != TaskStatus::Done && !spent;
        to_run += left[t];
    }
    std::cerr << "campaign " << config.name << " (dry run, nothing written)\n"
              << "  tasks: " << grid.n_tasks() << " = " << grid.n_realizations
              << " realization(s) x " << grid.n_models << " model(s) x " << grid.n_v << " v_col x "
              << grid.n_b << " B_off^2, N_tot = " << config.n_tot << "\n";
    if (file_exists) {
        std::cerr << "  " << file << ": same config; " << done << " done, " << failed << " failed, "
                  << to_run << " still to run\n";
    } else {
        std::cerr << "  " << file << " does not exist yet: all " << to_run << " tasks to run\n";
    }

    // Each model is timed on its own first task, a line as each is done: a step of a
    // frictionless model costs about half that of a frictional one, and the drag adds to it.
    std::cerr << "  calibration: " << calibration_steps
              << " steps of each model's first task, from the first contact on:\n";
    const auto build_start = Clock::now();
    AggregateCache cache(config);
    const RealizationAggregates& base = cache.get(0, config.material);
    const double b_max = impact_radius(base.target, base.projectile);
    double build_s = std::chrono::duration<double>(Clock::now() - build_start).count();
    std::vector<Calibration> cals;
    nlohmann::json calibration = nlohmann::json::array();
    for (const std::int64_t task : first_task_per_model(config)) {
        const std::string& name = config.models[cals.size()].name;
        const Calibration cal = calibrate(config, cache, task, calibration_steps);
        const double rate = static_cast<double>(config.n_tot) / cal.s_per_step;
        std::cerr << "    " << name << ": task " << cal.task << " (v_col " << cal.v_col
                  << " m/s, B_off^2 " << cal.b_off2 << "), " << cal.run_s << " s on "
                  << cal.threads << " thread(s): " << cal.s_per_step * 1e3 << " ms/step, " << rate
                  << " particle-steps/s\n";
        build_s += cal.build_s;
        calibration.push_back({{"model", name},
                               {"task", cal.task},
                               {"v_col_m_s", cal.v_col},
                               {"b_off2", cal.b_off2},
                               {"steps", calibration_steps},
                               {"threads", cal.threads},
                               {"wall_s", cal.run_s},
                               {"s_per_step", cal.s_per_step},
                               {"particle_steps_per_s", rate}});
        cals.push_back(cal);
    }
    const int threads = cals.front().threads;

    double steps_left = 0.0, steps_left_max = 0.0;
    double core_hours = 0.0, core_hours_max = 0.0;
    for (std::int64_t task = 0; task < grid.n_tasks(); ++task) {
        if (!left[static_cast<std::size_t>(task)]) continue;
        const TaskIndex index = grid.unflatten(task);
        const double s_per_step = cals[static_cast<std::size_t>(index.model)].s_per_step;
        const double steps = estimated_steps(config, index, b_max);
        const double steps_max = estimated_steps_max(config, index, b_max);
        steps_left += steps;
        steps_left_max += steps_max;
        core_hours += steps * s_per_step * threads / 3600.0;
        core_hours_max += steps_max * s_per_step * threads / 3600.0;
    }
    const int workers = std::max(ranks - 1, 1);
    const double wall_hours = core_hours / threads / workers;

    std::cerr << "  aggregates built in " << build_s << " s\n"
              << "  estimated steps left: " << steps_left << " (" << steps_left_max
              << " if every run is extended " << config.engine.end.max_extensions << " times)\n"
              << "  estimated cost left: " << core_hours << " core-hours (up to " << core_hours_max
              << "), about " << format_duration(wall_hours * 3600.0) << " of wall time on "
              << workers << " worker(s) x " << threads << " thread(s)\n"
              << "  (timed from the first contact on; the estimate has no fragment analysis or "
                 "I/O, and the contacts multiply and clamp as the aggregates compress, so a step "
                 "later in a run costs more: both figures are lower bounds, the second for runs "
                 "that are all extended)\n";
    const nlohmann::json report = {
        {"name", config.name},
        {"tasks", grid.n_tasks()},
        {"done", done},
        {"failed", failed},
        {"to_run", to_run},
        {"n_tot", config.n_tot},
        {"calibration", calibration},
        {"aggregate_build_s", build_s},
        {"b_max_m", b_max},
        {"estimated_steps_left", steps_left},
        {"estimated_steps_left_max", steps_left_max},
        {"core_hours_left", core_hours},
        {"core_hours_left_max", core_hours_max},
        {"workers", workers},
        {"wall_hours_left", wall_hours}};
    std::cout << report.dump(2) << "\n";
}

}  // namespace dem::campaign
