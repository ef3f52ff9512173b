// A fixed delay of N cycles: what goes in at cycle k comes out at cycle k + N.
#pragma once

#include <cstddef>
#include <vector>

namespace lipmwalk::sim {

template <typename T>
class DelayLine {
 public:
  /// A line of `delay` >= 0 cycles, initially holding `initial` in every slot.
  DelayLine(int delay, const T& initial)
      : buffer_(static_cast<std::size_t>(delay > 0 ? delay : 0), initial) {}

  /// Enters this cycle's value and returns the value entered `delay` cycles ago (the initial value
  /// during the first `delay` cycles; `value` itself for a delay of 0).
  T Push(const T& value) {
    if (buffer_.empty()) return value;
    T out = buffer_[head_];
    buffer_[head_] = value;
    head_ = (head_ + 1) % buffer_.size();
    return out;
  }

  /// The value the next Push returns, whatever it enters; nullptr for a delay of 0 (then it is the
  /// value entered).
  const T* Next() const { return buffer_.empty() ? nullptr : &buffer_[head_]; }

  /// Refills every slot with `value`.
  void Fill(const T& value) {
    for (T& slot : buffer_) slot = value;
    head_ = 0;
  }

  int delay() const { return static_cast<int>(buffer_.size()); }

 private:
  std::vector<T> buffer_;
  std::size_t head_ = 0;
};

}  // namespace lipmwalk::sim
