// A sample of a stream's frames, evenly spread over everything seen so far (the live solve's rolling identity,
// Session::stream_frame, docs/tracking.md "Live"). The offline identity estimate solves a sample of the take spread
// evenly over it (identity.h, max_sample_frames); a stream has no end to spread over, so the sample keeps every
// stride-th frame seen and, once full, halves itself (every other frame kept) and doubles the stride: at any time
// it holds the frames 0, s, 2s, ... of the stream, s the smallest power of two that fits them in the capacity.
// Deterministic (no random reservoir): the same stream gives the same sample, so the live solve stays reproducible.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace glissoir {

class StreamSample {
 public:
  // capacity: frames kept at most (>= 2); points: K.
  void reset(int capacity, int points);
  // Offers the stream's next frame with a face: 3K positions (track space), K validity flags. Returns whether kept.
  bool offer(const double* positions, const unsigned char* valid);
  // Frames offered so far, and kept.
  int seen() const { return seen_; }
  int size() const { return size_; }
  // The kept frames in stream order, as a take: 3K by size() positions, K * size() flags, size() valid counts.
  void take(Eigen::MatrixXd* track, std::vector<unsigned char>* valid, std::vector<int>* valid_count) const;

 private:
  int capacity_ = 0, points_ = 0, size_ = 0, seen_ = 0, stride_ = 1;
  Eigen::MatrixXd track_;               // 3K by capacity
  std::vector<unsigned char> valid_;    // K * capacity
  std::vector<int> valid_count_;        // capacity
};

}  // namespace glissoir
