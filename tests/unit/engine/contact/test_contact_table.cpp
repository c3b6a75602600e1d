// ContactTable::rebuild merge cases (style.md §6).
#include <gtest/gtest.h>

#include "engine/contact/contact_table.hpp"
#include "engine/core/errors.hpp"

namespace dem {
namespace {

Candidate pair(ParticleId lo, ParticleId hi) { return {PairKey{lo, hi}, lo, hi}; }

TEST(ContactTable, KeepsStateOfPairsThatStayAndResetsNewOnes) {
    ContactTable t;
    t.rebuild({pair(0, 1), pair(1, 2)}, 4, 4);
    ContactState live;
    live.in_contact = true;
    live.twist = 0.01;
    live.pointer_lo = Vec3(0.0, 0.6, 0.8);
    t.set_state(1, live);
    t.rebuild({pair(0, 3), pair(1, 2), pair(2, 3)}, 4, 4);
    ASSERT_EQ(t.size(), 3u);
    EXPECT_EQ(t.keys()[1], (PairKey{1, 2}));
    EXPECT_TRUE(t.state(1).in_contact);
    EXPECT_EQ(t.state(1).twist, 0.01);
    EXPECT_EQ(t.state(1).pointer_lo, Vec3(0.0, 0.6, 0.8)) << "every field moves with its pair";
    EXPECT_FALSE(t.state(0).in_contact);
    EXPECT_EQ(t.state(0).twist, 0.0) << "a new pair starts from the default state";
    EXPECT_FALSE(t.state(2).in_contact);
    EXPECT_EQ(t.count_in_contact(), 1u);
}

/// A state whose every field differs from the default and from the others.
ContactState every_field_set(double base) {
    ContactState s;
    s.pointer_lo = Vec3(base + 1, base + 2, base + 3);
    s.pointer_hi = Vec3(base + 4, base + 5, base + 6);
    s.normal = Vec3(base + 7, base + 8, base + 9);
    s.twist = base + 10;
    s.contact_ratio_sqrt = base + 11;
    s.in_contact = true;
    return s;
}

void expect_same(const ContactState& a, const ContactState& b) {
    EXPECT_EQ(a.pointer_lo, b.pointer_lo);
    EXPECT_EQ(a.pointer_hi, b.pointer_hi);
    EXPECT_EQ(a.normal, b.normal);
    EXPECT_EQ(a.twist, b.twist);
    EXPECT_EQ(a.contact_ratio_sqrt, b.contact_ratio_sqrt);
    EXPECT_EQ(a.in_contact, b.in_contact);
}

TEST(ContactTable, EveryFieldMovesWithItsPairAndNewPairsStartFromTheDefaultState) {
    // Three rebuilds, so the second one's scratch arrays (those of the first) hold live
    // states at the slots where the third puts new pairs.
    ContactTable t;
    t.rebuild({pair(0, 1), pair(0, 2), pair(1, 2)}, 3, 2);
    for (std::size_t e = 0; e < 3; ++e) t.set_state(e, every_field_set(10.0 * static_cast<double>(e)));
    t.rebuild({pair(0, 1), pair(0, 2), pair(1, 2)}, 3, 2);
    t.set_state(0, every_field_set(100.0));
    t.set_state(1, ContactState{});  // out of contact: may be dropped
    t.rebuild({pair(0, 1), pair(1, 2), pair(1, 3), pair(2, 3)}, 4, 2);
    ASSERT_EQ(t.size(), 4u);
    expect_same(t.state(0), every_field_set(100.0));
    expect_same(t.state(1), every_field_set(20.0));
    expect_same(t.state(2), ContactState{});
    expect_same(t.state(3), ContactState{});
}

TEST(ContactTable, DroppingALiveContactIsAnError) {
    ContactTable t;
    t.rebuild({pair(0, 1), pair(2, 3)}, 4, 4);
    ContactState live;
    live.in_contact = true;
    t.set_state(0, live);
    EXPECT_NO_THROW(t.rebuild({pair(0, 1)}, 4, 4)) << "a non-contact may be dropped";
    try {
        t.rebuild({pair(2, 3)}, 4, 4);
        FAIL() << "expected SimulationError";
    } catch (const SimulationError& e) {
        EXPECT_NE(std::string(e.what()).find("(0, 1)"), std::string::npos) << e.what();
    }
}

TEST(ContactTable, WithoutTangentialHistoryKeepsOnlyTheNormalFields) {
    ContactTable t;
    t.keep_tangential_history(false);
    t.rebuild({pair(0, 1), pair(1, 2)}, 3, 4);
    t.set_state(1, every_field_set(0.0));
    // Twice, so the second rebuild writes into the first one's scratch arrays.
    t.rebuild({pair(0, 2), pair(1, 2)}, 3, 4);
    t.rebuild({pair(0, 1), pair(0, 2), pair(1, 2)}, 3, 4);
    ContactState expected;  // the pair (1, 2) kept its normal history, nothing else
    expected.contact_ratio_sqrt = 11.0;
    expected.in_contact = true;
    expect_same(t.state(2), expected);
    expect_same(t.state(0), ContactState{});
    expect_same(t.state(1), ContactState{});
    EXPECT_TRUE(t.states().pointer_lo_x.empty()) << "the tangential fields take no memory";
    EXPECT_TRUE(t.states().twist.empty());
    EXPECT_EQ(t.states().contact_ratio_sqrt.size(), 3u);
}

TEST(ContactTable, CrossingEntriesListTheEntriesReachingIntoABlockFromAnEarlierOne) {
    ContactTable t;
    // Blocks of 2 particles: {0, 1}, {2, 3}, {4}.
    t.rebuild({pair(0, 1), pair(0, 2), pair(1, 2), pair(1, 4), pair(2, 3), pair(3, 4)}, 5, 2);
    // Into block 1 from block 0: entries 1 (0, 2) and 2 (1, 2); into block 2: entries 3
    // (1, 4) and 5 (3, 4); (0, 1) and (2, 3) stay in their block.
    EXPECT_EQ(t.crossing_offsets(), (std::vector<std::uint32_t>{0, 0, 2, 4}));
    EXPECT_EQ(t.crossing_entries(), (std::vector<std::uint32_t>{1, 2, 3, 5}));
    // After a rebuild that drops and adds pairs, the lists follow the new entries.
    t.rebuild({pair(0, 3), pair(2, 3), pair(2, 4)}, 5, 2);
    EXPECT_EQ(t.crossing_offsets(), (std::vector<std::uint32_t>{0, 0, 1, 2}));
    EXPECT_EQ(t.crossing_entries(), (std::vector<std::uint32_t>{0, 2}));
    // One block holds every entry: nothing crosses.
    t.rebuild({pair(0, 3), pair(2, 3), pair(2, 4)}, 5, 8);
    EXPECT_EQ(t.crossing_offsets(), (std::vector<std::uint32_t>{0, 0}));
    EXPECT_TRUE(t.crossing_entries().empty());
}

TEST(ContactTable, CrossingEntriesAlsoForABlockSizeThatIsNoPowerOfTwo) {
    ContactTable t;
    // Blocks of 3 particles: {0, 1, 2}, {3, 4, 5}; entries 1 (1, 3) and 2 (2, 5) cross.
    t.rebuild({pair(0, 1), pair(1, 3), pair(2, 5), pair(3, 4)}, 6, 3);
    EXPECT_EQ(t.crossing_offsets(), (std::vector<std::uint32_t>{0, 0, 2}));
    EXPECT_EQ(t.crossing_entries(), (std::vector<std::uint32_t>{1, 2}));
}

TEST(ContactTable, LoOffsetsDelimitEachParticlesEntriesAsLo) {
    ContactTable t;
    t.rebuild({pair(0, 1), pair(0, 3), pair(2, 3)}, 4, 4);
    // Particle 0 is lo of entries 0 and 1, particle 1 of none, 2 of entry 2, 3 of none.
    EXPECT_EQ(t.lo_offsets(), (std::vector<std::uint32_t>{0, 2, 2, 3, 3}));
}

}  // namespace
}  // namespace dem
