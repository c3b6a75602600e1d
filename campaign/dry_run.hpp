#pragma once
/// `dustdem campaign run --dry-run`: what a run would do, and what it would cost.

#include <cstdint>
#include <string>

#include "campaign/config.hpp"

namespace dem::campaign {

/** On rank 0: the task count, what `file` holds (read-only, if `file_exists`), and the
 *  core-hours left: each task's steps by the end rule times the time per step of its model,
 *  from a calibration run of `calibration_steps` steps of each model's first task in
 *  schedule order, timed from its first contact on. Writes the report on stderr and the
 *  same as JSON on stdout; changes nothing. `ranks`: the MPI ranks of the run (P − 1
 *  workers, at least one). Throws what the store or the engine throws. */
void dry_run(const CampaignConfig& config, const std::string& file, bool file_exists,
             std::int64_t calibration_steps, int ranks);

}  // namespace dem::campaign
