// ControllerSlot: validated swaps, versions, rollback; and a swap during evaluation from another
// thread never yields a mixed result (run under ThreadSanitizer in the tsan preset).
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <map>
#include <thread>

#include "fuzzy/controller_slot.h"
#include "fuzzy/rule_text.h"

namespace vireo::fuzzy {
namespace {

/// A 7×7 controller with two outputs whose ranges grow with the version, so every version gives
/// different values: a mixed result (one output from each version) would not match any version.
Definition versioned(std::uint64_t version) {
  Definition d;
  d.name = "swap";
  d.version = version;
  for (const char* n : {"e", "de"}) {
    Variable v;
    v.name = n;
    v.min = -100;
    v.max = 100;
    v.layout = Layout{};
    d.inputs.push_back(v);
  }
  const double scale = static_cast<double>(version);
  for (const char* n : {"u", "w"}) {
    OutputVariable o;
    o.name = n;
    o.min = -scale * (n[0] == 'u' ? 1 : 2);
    o.max = -o.min;
    o.layout = Layout{};
    o.layout->sector = 0.2;
    d.outputs.push_back(o);
  }
  const char* names[] = {"NB", "NM", "NS", "ZE", "PS", "PM", "PB"};
  Table t{"e", "de", "u", {}};
  for (int i = 0; i < 7; ++i) {
    std::vector<std::string> row;
    for (int j = 0; j < 7; ++j) row.emplace_back(names[std::clamp(i + j - 3, 0, 6)]);
    t.cells.push_back(row);
  }
  d.table = t;
  for (int i = 0; i < 7; ++i) {
    d.rules.push_back(
        *parse_rule(std::string("if e is ") + names[i] + " then w is " + names[6 - i]));
  }
  return d;
}

TEST(ControllerSlot, InstallsValidatedNewerVersionsAndRollsBack) {
  ControllerSlot slot(*Controller::compile(versioned(1)), 3);
  EXPECT_EQ(slot.current()->version(), 1u);
  EXPECT_TRUE(slot.install(versioned(2)).ok());
  EXPECT_EQ(slot.current()->version(), 2u);

  // An invalid definition is refused with its problems; version 2 keeps running.
  Definition bad = versioned(3);
  bad.inputs[0].max = -200;
  const auto refused = slot.install(bad);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.problems().front().code, ProblemCode::range_invalid);
  EXPECT_EQ(slot.current()->version(), 2u);

  // A version not above the highest installed is refused.
  const auto stale = slot.install(versioned(2));
  ASSERT_FALSE(stale.ok());
  EXPECT_EQ(stale.problems().front().code, ProblemCode::version_not_newer);

  EXPECT_TRUE(slot.install(versioned(5)).ok());
  EXPECT_EQ(slot.history(), (std::vector<std::uint64_t>{1, 2, 5}));
  ASSERT_TRUE(slot.rollback(1).ok());
  EXPECT_EQ(slot.current()->version(), 1u);
  const auto unknown = slot.rollback(4);
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.problems().front().code, ProblemCode::version_unknown);
  EXPECT_EQ(slot.current()->version(), 1u);

  // The history is bounded: the oldest version goes first, and cannot be rolled back to.
  EXPECT_TRUE(slot.install(versioned(6)).ok());
  EXPECT_EQ(slot.history(), (std::vector<std::uint64_t>{2, 5, 6}));
  ASSERT_TRUE(slot.rollback(2).ok());
  EXPECT_EQ(slot.current()->version(), 2u);
  EXPECT_TRUE(slot.install(versioned(7)).ok());
  EXPECT_EQ(slot.history(), (std::vector<std::uint64_t>{5, 6, 7}));
  EXPECT_FALSE(slot.rollback(2).ok());
  EXPECT_EQ(slot.current()->version(), 7u);
}

TEST(ControllerSlot, SwapDuringEvaluationNeverYieldsAMixedResult) {
  constexpr std::uint64_t kVersions = 60;
  const std::vector<std::array<double, 2>> inputs = {{3, -2},      {-57, 12}, {88, 40},
                                                     {-100, -100}, {15.5, 0}, {250, -3}};
  // The expected outputs of every version, computed before any thread starts.
  std::map<std::uint64_t, std::vector<std::array<double, 2>>> expected;
  for (std::uint64_t v = 1; v <= kVersions; ++v) {
    const auto c = Controller::compile(versioned(v));
    ASSERT_TRUE(c.ok());
    for (const auto& in : inputs) {
      std::array<double, 2> out{};
      c->evaluate(in, out);
      expected[v].push_back(out);
    }
  }

  ControllerSlot slot(*Controller::compile(versioned(1)), 8);
  std::atomic<bool> done{false};
  std::atomic<long> mismatches{0};
  std::array<std::atomic<long>, 2> ticks{};
  std::array<long, 2> seen_versions{};
  auto reader = [&](int id) {
    std::uint64_t last_seen = 0;
    while (!done.load(std::memory_order_acquire)) {
      // One tick: one snapshot for the whole evaluation.
      const ControllerSlot::Snapshot snap = slot.current();
      const auto& want = expected.at(snap->version());
      for (std::size_t k = 0; k < inputs.size(); ++k) {
        std::array<double, 2> out{};
        snap->evaluate(inputs[k], out);
        if (out != want[k]) mismatches.fetch_add(1, std::memory_order_relaxed);
      }
      if (snap->version() != last_seen) {
        last_seen = snap->version();
        ++seen_versions[static_cast<std::size_t>(id)];
      }
      ticks[static_cast<std::size_t>(id)].fetch_add(1, std::memory_order_release);
    }
  };
  std::thread r0(reader, 0), r1(reader, 1);
  // Each swap lands while both readers are evaluating: the writer waits for each to finish two
  // more ticks (so at least one begun after the swap) before the next swap.
  auto let_readers_tick = [&] {
    const long t0 = ticks[0].load(std::memory_order_acquire);
    const long t1 = ticks[1].load(std::memory_order_acquire);
    while (ticks[0].load(std::memory_order_acquire) < t0 + 2 ||
           ticks[1].load(std::memory_order_acquire) < t1 + 2) {
      std::this_thread::yield();
    }
  };
  std::thread writer([&] {
    for (std::uint64_t v = 2; v <= kVersions; ++v) {
      EXPECT_TRUE(slot.install(versioned(v)).ok());
      let_readers_tick();
      if (v % 7 == 0) {
        EXPECT_TRUE(slot.rollback(v - 3).ok());
        let_readers_tick();
      }
    }
    done.store(true, std::memory_order_release);
  });
  writer.join();
  r0.join();
  r1.join();
  EXPECT_GE(seen_versions[0], static_cast<long>(kVersions));
  EXPECT_GE(seen_versions[1], static_cast<long>(kVersions));
  EXPECT_EQ(mismatches.load(), 0);
  EXPECT_EQ(slot.current()->version(), kVersions);
}

}  // namespace
}  // namespace vireo::fuzzy
