// The generator's two-stage pipeline: jobs are processed in submission order, never more than the
// slot count are in flight, and a worker exception reaches finish() without a hang.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "spherebench/sim/slot_pipeline.h"

namespace sb::sim {
namespace {

struct Job {
  int value = 0;
};

TEST(SlotPipeline, JobsAreProcessedInSubmissionOrder) {
  std::vector<int> seen;
  SlotPipeline<Job> pipeline(3, [&](Job& j) {
    // Uneven work, so a pipeline that reordered would show it.
    if (j.value % 7 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
    seen.push_back(j.value);
  });
  for (int i = 0; i < 200; ++i) {
    const std::size_t slot = pipeline.acquire();
    pipeline.job(slot).value = i;
    pipeline.submit(slot);
  }
  pipeline.finish();
  ASSERT_EQ(seen.size(), 200u);
  for (int i = 0; i < 200; ++i) EXPECT_EQ(seen[static_cast<std::size_t>(i)], i);
}

TEST(SlotPipeline, NoMoreThanTheSlotCountIsInFlight) {
  std::atomic<int> submitted{0}, processed{0};
  int worst = 0;
  SlotPipeline<Job> pipeline(4, [&](Job&) {
    std::this_thread::sleep_for(std::chrono::microseconds(100));
    ++processed;
  });
  for (int i = 0; i < 100; ++i) {
    const std::size_t slot = pipeline.acquire();
    // acquire() returned: at most 3 others are still unprocessed.
    worst = std::max(worst, submitted.load() - processed.load());
    pipeline.submit(slot);
    ++submitted;
  }
  pipeline.finish();
  EXPECT_EQ(processed.load(), 100);
  EXPECT_LE(worst, 3);
}

TEST(SlotPipeline, AWorkerExceptionIsRethrownByFinishAndLaterJobsAreSkipped) {
  int processed = 0;
  SlotPipeline<Job> pipeline(2, [&](Job& j) {
    ++processed;
    if (j.value == 5) throw std::runtime_error("disk full at job 5");
  });
  for (int i = 0; i < 50; ++i) {
    const std::size_t slot = pipeline.acquire();
    pipeline.job(slot).value = i;
    pipeline.submit(slot);
  }
  try {
    pipeline.finish();
    FAIL() << "finish() did not rethrow";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "disk full at job 5");
  }
  EXPECT_EQ(processed, 6);  // jobs 0 … 5; the rest were skipped, their slots released
}

}  // namespace
}  // namespace sb::sim
