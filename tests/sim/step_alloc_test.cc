// No heap allocation in a step after the first (issue 14): this binary replaces the global
// operator new and delete with counting versions, runs the pedestrian example
// (models/e_ped50el.xml) and counts the allocations of 1,000 steps after the first one,
// under EULER (the deck's method) and under RUNGE_KUTTA.

#include <execinfo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

#include "manikin/sim/compile.h"
#include "manikin/sim/step.h"

namespace {

std::atomic<long> g_allocations{0};
// While set (MANIKIN_ALLOC_TRACE=1 in the environment, during the counted steps), every
// allocation prints its call stack to stderr, to find what allocated.
std::atomic<bool> g_trace{false};

void Trace() {
  if (!g_trace.load(std::memory_order_relaxed)) return;
  void* frames[24];
  const int n = backtrace(frames, 24);
  backtrace_symbols_fd(frames, n, STDERR_FILENO);
  (void)!write(STDERR_FILENO, "--\n", 3);
}

void* CountedAllocation(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  Trace();
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* CountedAlignedAllocation(std::size_t size, std::align_val_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  Trace();
  const std::size_t a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}

}  // namespace

// The replaceable global allocation functions ([new.delete]): every form counts.
void* operator new(std::size_t size) { return CountedAllocation(size); }
void* operator new[](std::size_t size) { return CountedAllocation(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return CountedAllocation(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return CountedAllocation(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t a) {
  return CountedAlignedAllocation(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return CountedAlignedAllocation(size, a);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace manikin::sim {
namespace {

Model Pedestrian() {
  Diagnostics diag;
  std::optional<Model> m =
      CompileDeckFile(std::string(MANIKIN_SOURCE_DIR) + "/models/e_ped50el.xml", {}, diag);
  EXPECT_TRUE(m.has_value()) << "models/e_ped50el.xml does not compile";
  return m ? std::move(*m) : Model{};
}

// The allocations of `steps` steps after the first.
long AllocationsAfterTheFirstStep(const Model& m, int steps) {
  State s = MakeInitialState(m);
  Data d;
  EXPECT_EQ(Step(m, s, d), "");
  void* warm[1];
  backtrace(warm, 1);  // loads what backtrace needs before counting
  const long before = g_allocations.load();
  g_trace = std::getenv("MANIKIN_ALLOC_TRACE") != nullptr;
  bool failed = false;
  for (int i = 0; i < steps && !failed; ++i) failed = !Step(m, s, d).empty();
  g_trace = false;
  const long count = g_allocations.load() - before;
  EXPECT_FALSE(failed) << "the step failed at t = " << s.time;
  return count;
}

// The counter counts (else the tests below could not fail).
TEST(StepAllocationTest, TheCounterCounts) {
  const long before = g_allocations.load();
  auto* p = new std::string(100, 'x');
  delete p;
  EXPECT_GE(g_allocations.load() - before, 2);
}

TEST(StepAllocationTest, EulerStepsOfThePedestrianExampleDoNotAllocate) {
  const Model m = Pedestrian();
  ASSERT_FALSE(m.runge_kutta);
  ASSERT_GT(m.contact_pairs.size(), 0u);
  EXPECT_EQ(AllocationsAfterTheFirstStep(m, 1000), 0);
}

// Facet contact (CONTACT.MB_FE): a box whose facet bottom rests on a plane, touching
// through every step.
TEST(StepAllocationTest, StepsWithFacetContactDoNotAllocate) {
  Diagnostics diag;
  const std::optional<Model> m = CompileDeckFile(
      std::string(MANIKIN_SOURCE_DIR) + "/tests/data/facets/box_on_plane.xml", {}, diag);
  ASSERT_TRUE(m.has_value());
  ASSERT_EQ(m->fe_contact_pairs.size(), 1u);
  EXPECT_EQ(AllocationsAfterTheFirstStep(*m, 1000), 0);
}

TEST(StepAllocationTest, RungeKuttaStepsOfThePedestrianExampleDoNotAllocate) {
  Model m = Pedestrian();
  m.runge_kutta = true;
  EXPECT_EQ(AllocationsAfterTheFirstStep(m, 1000), 0);
}

}  // namespace
}  // namespace manikin::sim
