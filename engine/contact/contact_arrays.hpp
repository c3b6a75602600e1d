#pragma once
/**
 * ContactArrays: the contact histories of a ContactTable as one array per field (structure of
 * arrays over entries, in entry order), so the contact phase reads and writes each field of a
 * block of consecutive entries as one vector (engine/contact/contact_block.hpp). The fields are
 * those of ContactState (engine/contact/state.hpp), which stays the one-contact view: get()
 * and set() convert. A model without tangential springs reads only the normal history
 * (contact_ratio_sqrt, in_contact): with `tangential` false the pointer, normal and twist
 * fields stay empty, get() gives their defaults and set() drops them.
 */

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "engine/contact/state.hpp"
#include "engine/core/headroom.hpp"

namespace dem {

struct ContactArrays {
    std::vector<double> pointer_lo_x, pointer_lo_y, pointer_lo_z;  ///< n_i [1]
    std::vector<double> pointer_hi_x, pointer_hi_y, pointer_hi_z;  ///< n_j [1]
    std::vector<double> normal_x, normal_y, normal_z;              ///< n_c, last evaluation [1]
    std::vector<double> twist;                                     ///< φ [rad]
    std::vector<double> contact_ratio_sqrt;                        ///< x = sqrt(a/a0) [1]
    std::vector<std::uint8_t> in_contact;                          ///< 1 in contact, else 0
    bool tangential = true;  ///< whether the pointer, normal and twist fields are kept

    std::size_t size() const { return in_contact.size(); }

    /// Resizes every kept field to n entries (with headroom: engine/core/headroom.hpp); new
    /// entries hold the default ContactState.
    void resize(std::size_t n) {
        for (std::vector<double>* f : doubles()) {
            resize_with_headroom(*f, tangential || f == &contact_ratio_sqrt ? n : 0);
        }
        resize_with_headroom(in_contact, n);
    }

    ContactState get(std::size_t e) const {
        ContactState s;
        if (tangential) {
            s.pointer_lo = Vec3(pointer_lo_x[e], pointer_lo_y[e], pointer_lo_z[e]);
            s.pointer_hi = Vec3(pointer_hi_x[e], pointer_hi_y[e], pointer_hi_z[e]);
            s.normal = Vec3(normal_x[e], normal_y[e], normal_z[e]);
            s.twist = twist[e];
        }
        s.contact_ratio_sqrt = contact_ratio_sqrt[e];
        s.in_contact = in_contact[e] != 0;
        return s;
    }

    void set(std::size_t e, const ContactState& s) {
        if (tangential) {
            pointer_lo_x[e] = s.pointer_lo.x();
            pointer_lo_y[e] = s.pointer_lo.y();
            pointer_lo_z[e] = s.pointer_lo.z();
            pointer_hi_x[e] = s.pointer_hi.x();
            pointer_hi_y[e] = s.pointer_hi.y();
            pointer_hi_z[e] = s.pointer_hi.z();
            normal_x[e] = s.normal.x();
            normal_y[e] = s.normal.y();
            normal_z[e] = s.normal.z();
            twist[e] = s.twist;
        }
        contact_ratio_sqrt[e] = s.contact_ratio_sqrt;
        in_contact[e] = s.in_contact ? 1 : 0;
    }

    /// Marks an entry of gather()'s `from` that continues no old entry.
    static constexpr std::uint32_t no_entry = 0xffffffffU;

    /// Every entry k < size() of this becomes entry from[k] of `old`, or the default
    /// ContactState where from[k] is no_entry. One loop per kept field (both must keep the
    /// same ones), each split over `threads` OpenMP threads (at N_tot = 1e5 the copy is a
    /// few ms, a step's worth).
    void gather(const ContactArrays& old, const std::uint32_t* from, int threads = 1) {
        const std::size_t n = size();
        const auto mine = doubles();
        const auto theirs = old.doubles();
#pragma omp parallel num_threads(threads)
        {
            for (std::size_t f = 0; f < mine.size(); ++f) {
                if (mine[f]->empty()) continue;  // not kept
                double* to = mine[f]->data();
                const double* src = theirs[f]->data();
#pragma omp for schedule(static) nowait
                for (std::size_t k = 0; k < n; ++k) {
                    to[k] = from[k] != no_entry ? src[from[k]] : 0.0;
                }
            }
#pragma omp for schedule(static) nowait
            for (std::size_t k = 0; k < n; ++k) {
                in_contact[k] = from[k] != no_entry ? old.in_contact[from[k]] : std::uint8_t{0};
            }
        }
    }

    void swap(ContactArrays& other) noexcept {
        const auto mine = doubles();
        const auto theirs = other.doubles();
        for (std::size_t f = 0; f < mine.size(); ++f) mine[f]->swap(*theirs[f]);
        in_contact.swap(other.in_contact);
        std::swap(tangential, other.tangential);
    }

private:
    std::array<std::vector<double>*, 11> doubles() {
        return {&pointer_lo_x, &pointer_lo_y, &pointer_lo_z, &pointer_hi_x, &pointer_hi_y,
                &pointer_hi_z, &normal_x,     &normal_y,     &normal_z,     &twist,
                &contact_ratio_sqrt};
    }
    std::array<const std::vector<double>*, 11> doubles() const {
        return {&pointer_lo_x, &pointer_lo_y, &pointer_lo_z, &pointer_hi_x, &pointer_hi_y,
                &pointer_hi_z, &normal_x,     &normal_y,     &normal_z,     &twist,
                &contact_ratio_sqrt};
    }
};

}  // namespace dem
