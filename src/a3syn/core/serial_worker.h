#pragma once
// One background thread that runs posted jobs in order: work a caller overlaps with its own
// computing (a run's view PNGs encode on the second core while the fit runs on the first).
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace a3syn {

class SerialWorker {
 public:
  SerialWorker() = default;
  SerialWorker(const SerialWorker&) = delete;
  SerialWorker& operator=(const SerialWorker&) = delete;
  //! Waits for the posted jobs (drain()).
  ~SerialWorker();

  //! Queues job (the thread starts with the first one). After a job has thrown, later jobs
  //! are dropped until wait() has reported it.
  void post(std::function<void()> job);
  //! Returns when every posted job has finished; rethrows the first exception one threw.
  void wait();
  //! wait() that drops an exception instead (for paths already failing, and destructors).
  void drain() noexcept;

 private:
  void run();

  std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::deque<std::function<void()>> jobs_;
  std::exception_ptr error_;
  bool busy_ = false, stop_ = false;
  std::thread thread_;
};

}  // namespace a3syn
