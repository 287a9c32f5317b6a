#include "strata/render/upload_progress.hpp"

#include <algorithm>
#include <utility>

namespace strata {

void UploadProgress::expect(int uploads) {
  std::lock_guard lock(mutex_);
  if (done_ == total_) done_ = total_ = 0;
  total_ += uploads;
  expected_ += uploads;
}

void UploadProgress::settle() {
  std::lock_guard lock(mutex_);
  if (expected_ == 0) return;
  total_ -= std::exchange(expected_, 0);
  report();
}

void UploadProgress::planned(int uploads) {
  std::lock_guard lock(mutex_);
  const int claimed = std::min(uploads, expected_);
  expected_ -= claimed;
  if (uploads == claimed) return;
  if (done_ == total_) done_ = total_ = 0;  // the last burst is complete: a new one
  total_ += uploads - claimed;
}

void UploadProgress::uploaded() {
  std::lock_guard lock(mutex_);
  ++done_;
  report();
}

void UploadProgress::abandoned(int uploads) {
  std::lock_guard lock(mutex_);
  total_ -= uploads;
  report();
}

void UploadProgress::report() {
  if (callback_) callback_(done_, total_);
}

}  // namespace strata
