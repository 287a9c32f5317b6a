#pragma once
// One persistent host thread that runs the jobs posted to it, in order. The device pool gives each
// device one, created with the renderer and fed each frame's work, so no frame creates a thread; an
// async step ring has one more for its uploads.
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace strata {

class WorkerThread {
 public:
  WorkerThread();
  // Runs what was posted, then joins.
  ~WorkerThread();
  WorkerThread(const WorkerThread&) = delete;
  WorkerThread& operator=(const WorkerThread&) = delete;

  void post(std::function<void()> job);
  // Blocks until every job posted so far has run. Returns the first exception they threw since the
  // previous wait (null when none) and forgets it; a job that throws does not stop the later ones.
  std::exception_ptr wait();

 private:
  void loop();

  std::mutex mutex_;
  std::condition_variable work_, idle_;
  std::deque<std::function<void()>> jobs_;
  bool running_ = false;  // a job is being run
  bool stopping_ = false;
  std::exception_ptr failure_;
  std::thread thread_;  // declared last: started once the members it uses exist
};

}  // namespace strata
