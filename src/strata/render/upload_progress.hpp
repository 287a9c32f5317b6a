#pragma once
// MultiDeviceOptions::on_upload: (done, total) brick uploads, counted in bursts. A burst is the uploads
// planned while earlier ones are still counting: the renderer's start-up (counted ahead, so its first
// report already has the whole total), the steps a frame uploads inline, the async ring's prefetch.
// done counts each brick of a step made resident (uploaded, or judged empty and skipped); the last
// report of a burst has done == total, and the next burst counts from 0 again. Thread-safe: reports
// are made one at a time, under a lock, from whichever thread uploaded.
#include <functional>
#include <mutex>

namespace strata {

class UploadProgress {
 public:
  using Callback = std::function<void(int done, int total)>;
  explicit UploadProgress(Callback callback) : callback_(std::move(callback)) {}

  // Uploads about to be planned, counted into the total now (start-up).
  void expect(int uploads);
  // Forgets what expect() counted and no upload claimed.
  void settle();
  // A batch of uploads begins: claimed from what expect() counted, else added to the total.
  void planned(int uploads);
  void uploaded();
  // A batch stopped early (cancelled, failed): its remaining uploads leave the total.
  void abandoned(int uploads);

 private:
  void report();

  Callback callback_;
  std::mutex mutex_;
  int done_ = 0, total_ = 0, expected_ = 0;
};

// One batch of planned uploads; the ones not reported done when it goes are abandoned.
class UploadBatch {
 public:
  UploadBatch(UploadProgress* progress, int uploads) : progress_(progress), left_(uploads) {
    if (progress_ != nullptr) progress_->planned(uploads);
  }
  ~UploadBatch() {
    if (progress_ != nullptr && left_ > 0) progress_->abandoned(left_);
  }
  UploadBatch(const UploadBatch&) = delete;
  UploadBatch& operator=(const UploadBatch&) = delete;
  void uploaded() {
    --left_;
    if (progress_ != nullptr) progress_->uploaded();
  }

 private:
  UploadProgress* progress_;
  int left_;
};

}  // namespace strata
