#pragma once
/**
 * The contact phase of a force evaluation: every candidate pair of a run of table entries
 * turned into its force and torques, stored per entry, with its history updated and its
 * ledger increments summed (Simulation::compute_forces calls it per chunk of entries, and
 * then sums each particle's entries).
 *
 * evaluate_contacts() works on blocks of consecutive entries whose fields (ContactArrays) and
 * gathered kinematics are plain arrays, in `#pragma omp simd` loops the compiler vectorises:
 * the JKR Newton step, the drag, the springs' displacements, forces and torques, and the
 * twist update are computed for every lane of a block at once, branches turned into masks.
 * A block where a spring clamp acts (in a collision, one block in three: mostly rolling and
 * twisting clamps) runs a clamp pass, the clamps of evaluate() lane by lane in the same
 * vector arithmetic. The lanes that need the rare paths — a contact created or broken, a
 * Newton step that falls back to the closed form — are handed to evaluate() of
 * engine/contact/model.hpp one at a time, which stays the one definition of the physics.
 * Each lane performs the same floating-point operations, in the same order, as evaluate()
 * does for its contact, and the ledger increments are summed in entry order, so the result
 * is bitwise that of evaluate_contacts_one_by_one() (tests/unit/engine/contact/
 * test_contact_block pins it) and never depends on the block a contact falls in.
 */

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/contact/contact_arrays.hpp"
#include "engine/contact/model.hpp"
#include "engine/core/vec3.hpp"

namespace dem {

/// A contact created or broken during a force evaluation.
struct ContactEvent {
    std::uint32_t entry;   ///< table entry
    ContactForces forces;  ///< its force and torques at this evaluation
    bool created;          ///< true: created; false: broken
};

/// What the contact phase reads: per particle (storage order) and per entry (lo, hi).
struct ContactPhaseInput {
    const Vec3* position;          ///< x [m]
    /// The velocity the drag reads [m s^-1]: in a step, each particle's v(t + Δt) predicted
    /// as v(t + Δt/2) + ½Δt F(t)/m1, second order (physics.md §4); unused if undamped.
    const Vec3* velocity;
    const Vec3* angular_velocity;  ///< ω at the half step [rad s^-1]; unused if frictionless
    const std::uint32_t* lo;       ///< lo particle of each entry
    const std::uint32_t* hi;       ///< hi particle of each entry
    double dt = 0.0;               ///< Δt [s]; 0 for the initial evaluation
    bool rotate_pointers = false;  ///< turn each live contact's pointers by Δt ω first
};

/// Where the contact phase writes. Events are appended in entry order; `bad_entry` gets the
/// first entry (if it is still −1) whose force or torque is not finite.
struct ContactPhaseOutput {
    Vec3* force;      ///< per entry: the force on its lo particle (−force on hi) [N]
    Vec3* torque_lo;  ///< per entry: the torque on its lo particle [N m]; nullptr if frictionless
    Vec3* torque_hi;  ///< per entry: the torque on its hi particle [N m]; nullptr if frictionless
    std::vector<ContactEvent>* events;
    ContactTally* tally;
    std::int64_t* bad_entry;
};

/// The instruction sets of this binary: what the engine was compiled for, and which
/// compilation of the block loops this CPU runs (they are built for AVX-512, AVX2 and the
/// build's target, and chosen at load time; all give bitwise the same results).
struct InstructionSet {
    std::string built_for;       ///< e.g. "x86-64 baseline (portable build)"
    std::string contact_kernel;  ///< e.g. "x86-64-v4 (AVX-512)"; "as built" if neither
};
InstructionSet instruction_set();

/// Entries [begin, end) of `states`, vectorised in blocks (see above). The outputs hold
/// the force acting from the next opening kick: zero for a contact broken now (its
/// continuation force acts through its event).
void evaluate_contacts(const ContactModel& model, ContactArrays& states, std::size_t begin,
                       std::size_t end, const ContactPhaseInput& in, const ContactPhaseOutput& out);

/// The same, one entry at a time through evaluate(): the reference the blocks reproduce,
/// used for the initial evaluation (dt = 0).
void evaluate_contacts_one_by_one(const ContactModel& model, ContactArrays& states,
                                  std::size_t begin, std::size_t end, const ContactPhaseInput& in,
                                  const ContactPhaseOutput& out);

}  // namespace dem
