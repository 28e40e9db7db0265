#include "core/stream_sample.h"

#include <algorithm>

namespace glissoir {

void StreamSample::reset(int capacity, int points) {
  capacity_ = std::max(2, capacity);
  points_ = std::max(0, points);
  size_ = seen_ = 0;
  stride_ = 1;
  track_.setZero(3 * points_, capacity_);
  valid_.assign(static_cast<size_t>(points_) * capacity_, 0);
  valid_count_.assign(capacity_, 0);
}

bool StreamSample::offer(const double* positions, const unsigned char* valid) {
  const int index = seen_++;
  if (index % stride_ != 0) return false;
  if (size_ == capacity_) {
    // Full: keep the frames at even places (0, 2s, 4s, ...), the stride doubles; this frame (a multiple of s) is
    // kept only if it is a multiple of the new stride.
    const int kept = (size_ + 1) / 2;
    for (int c = 1; c < kept; ++c) {
      track_.col(c) = track_.col(2 * c);
      std::copy_n(valid_.begin() + static_cast<size_t>(2 * c) * points_, points_, valid_.begin() + static_cast<size_t>(c) * points_);
      valid_count_[c] = valid_count_[2 * c];
    }
    size_ = kept;
    stride_ *= 2;
    if (index % stride_ != 0) return false;
  }
  track_.col(size_) = Eigen::Map<const Eigen::VectorXd>(positions, 3 * points_);
  int count = 0;
  for (int i = 0; i < points_; ++i) count += valid[i] ? 1 : 0;
  std::copy_n(valid, points_, valid_.begin() + static_cast<size_t>(size_) * points_);
  valid_count_[size_] = count;
  ++size_;
  return true;
}

void StreamSample::take(Eigen::MatrixXd* track, std::vector<unsigned char>* valid, std::vector<int>* valid_count) const {
  *track = track_.leftCols(size_);
  valid->assign(valid_.begin(), valid_.begin() + static_cast<size_t>(size_) * points_);
  valid_count->assign(valid_count_.begin(), valid_count_.begin() + size_);
}

}  // namespace glissoir
