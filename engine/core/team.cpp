#include "core/team.hpp"

#include <stdexcept>
#include <string>

namespace vibrochute {
namespace {

// A waiting member spins briefly (a step's parallel parts are microseconds apart), then yields its
// core (when threads outnumber free cores, the member being waited for gets to run), then sleeps.
constexpr int kSpins = 1 << 9, kYields = 1 << 11;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Waits until `a` differs from `old`: spins, yields, then sleeps on the atomic.
template <class T>
T await_change(const std::atomic<T>& a, T old) {
  for (int k = 0; k < kSpins; ++k) {
    const T v = a.load(std::memory_order_acquire);
    if (v != old) return v;
    cpu_relax();
  }
  for (int k = 0; k < kYields; ++k) {
    const T v = a.load(std::memory_order_acquire);
    if (v != old) return v;
    std::this_thread::yield();
  }
  for (;;) {
    a.wait(old, std::memory_order_acquire);
    const T v = a.load(std::memory_order_acquire);
    if (v != old) return v;
  }
}

}  // namespace

Team::Team(int size) : size_(size) {
  if (size < 1 || size > 1024)
    throw std::invalid_argument("team: threads must be 1 ... 1024, got " + std::to_string(size));
  errors_.resize(static_cast<std::size_t>(size));
  threads_.reserve(static_cast<std::size_t>(size - 1));
  for (int m = 1; m < size; ++m) threads_.emplace_back([this, m] { work(m); });
}

Team::~Team() {
  if (threads_.empty()) return;
  stop_ = true;
  epoch_.fetch_add(1, std::memory_order_release);
  epoch_.notify_all();
  for (auto& t : threads_) t.join();
}

void Team::work(int member) {
  std::uint32_t seen = 0;
  for (;;) {
    seen = await_change(epoch_, seen);
    if (stop_) return;
    try {
      fn_(ctx_, member);
    } catch (...) {
      errors_[static_cast<std::size_t>(member)] = std::current_exception();
    }
    if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) pending_.notify_one();
  }
}

void Team::sync() {
  if (size_ == 1) return;
  const std::uint32_t generation = barrier_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) == size_ - 1) {
    arrived_.store(0, std::memory_order_relaxed);
    barrier_.fetch_add(1, std::memory_order_release);
    barrier_.notify_all();
  } else {
    await_change(barrier_, generation);
  }
}

void Team::run_erased(void (*fn)(void*, int), void* ctx) {
  fn_ = fn;
  ctx_ = ctx;
  ++runs_;
  pending_.store(size_ - 1, std::memory_order_relaxed);
  epoch_.fetch_add(1, std::memory_order_release);  // publishes fn_, ctx_ and pending_
  epoch_.notify_all();
  try {
    fn(ctx, 0);
  } catch (...) {
    errors_[0] = std::current_exception();
  }
  for (int left = pending_.load(std::memory_order_acquire); left != 0; left = pending_.load(std::memory_order_acquire))
    await_change(pending_, left);
  for (auto& e : errors_)
    if (e) {
      std::exception_ptr first = e;
      for (auto& x : errors_) x = nullptr;
      std::rethrow_exception(first);
    }
}

}  // namespace vibrochute
