// The live solve's sample of a stream's frames (core/stream_sample.h): evenly spread over every frame offered, the
// same frames for the same stream, never more than its capacity.
#include <gtest/gtest.h>

#include <vector>

#include "core/stream_sample.h"

namespace glissoir {
namespace {

TEST(StreamSample, KeepsEveryStrideThFrameWithinItsCapacity) {
  const int k = 2, capacity = 6;
  StreamSample sample;
  sample.reset(capacity, k);
  std::vector<unsigned char> valid = {1, 0};
  for (int t = 0; t < 50; ++t) {
    // Frame t's first coordinate says which frame it is.
    std::vector<double> x(3 * k, 0.0);
    x[0] = t;
    sample.offer(x.data(), valid.data());
    EXPECT_LE(sample.size(), capacity);
    Eigen::MatrixXd track;
    std::vector<unsigned char> flags;
    std::vector<int> count;
    sample.take(&track, &flags, &count);
    ASSERT_EQ(track.cols(), sample.size());
    // Frames 0, s, 2s, ...: s the smallest power of two that fits every frame offered in the capacity.
    int stride = 1;
    while ((t / stride) + 1 > capacity) stride *= 2;
    ASSERT_EQ(sample.size(), t / stride + 1) << "after frame " << t;
    for (int c = 0; c < sample.size(); ++c) {
      EXPECT_EQ(track(0, c), c * stride) << "after frame " << t;
      EXPECT_EQ(count[c], 1);
      EXPECT_EQ(flags[static_cast<size_t>(c) * k], 1);
      EXPECT_EQ(flags[static_cast<size_t>(c) * k + 1], 0);
    }
  }
  EXPECT_EQ(sample.seen(), 50);
}

}  // namespace
}  // namespace glissoir
