#include "smbc/sim/batch.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

namespace smbc::sim {

std::vector<std::optional<SimResult>> run_batch(const std::vector<Scenario>& scenarios, unsigned jobs,
                                                const std::function<bool()>& stop,
                                                const std::function<void(std::size_t)>& after_each) {
  std::vector<std::optional<SimResult>> results(scenarios.size());
  if (jobs == 0) jobs = std::max(1u, std::thread::hardware_concurrency());
  jobs = static_cast<unsigned>(std::min<std::size_t>(jobs, std::max<std::size_t>(1, scenarios.size())));

  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;  // guards error, finished and the after_each calls
  std::exception_ptr error;
  std::size_t finished = 0;
  // stop is the caller's: asked by one worker at a time.
  const auto should_stop = [&] {
    if (failed.load()) return true;
    if (!stop) return false;
    const std::lock_guard lock(mutex);
    return stop();
  };

  const auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < scenarios.size();) {
      try {
        if (should_stop()) return;
        Simulation sim(scenarios[i]);
        bool cut = false;
        while (sim.step()) {
          if (should_stop()) {
            cut = true;
            break;
          }
        }
        if (cut) return;
        results[i] = sim.result();
        const std::lock_guard lock(mutex);
        ++finished;
        if (after_each) after_each(finished);
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
        failed = true;
        return;
      }
    }
  };
  std::vector<std::thread> workers;
  for (unsigned k = 1; k < jobs; ++k) workers.emplace_back(work);
  work();
  for (auto& w : workers) w.join();
  if (error) std::rethrow_exception(error);
  return results;
}

}  // namespace smbc::sim
