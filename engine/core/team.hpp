#pragma once
// A fixed team of threads that run one function together and return together (fork-join): one
// simulation's step on several cores. Work is always shared by fixed index ranges (share()), never
// by whoever is free first, and every sum keeps its serial order, so a result does not depend on
// the number of threads, bit for bit. Members wait by spinning briefly (a step's parallel parts are
// microseconds apart), then yielding (threads may outnumber free cores), then sleeping on the
// atomic (futex), so an idle team costs nothing.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <thread>
#include <type_traits>
#include <vector>

namespace vibrochute {

// The share of n items (contiguous, ascending) of member t of a team of `size`: fixed by (n, t, size).
struct Range {
  std::size_t begin, end;
};
inline Range share(std::size_t n, int member, int size) {
  const auto t = static_cast<std::size_t>(member), s = static_cast<std::size_t>(size);
  return {n * t / s, n * (t + 1) / s};
}

class Team {
 public:
  // size >= 1 members: the caller is member 0 and size - 1 threads are started.
  explicit Team(int size);
  ~Team();
  Team(const Team&) = delete;
  Team& operator=(const Team&) = delete;

  int size() const { return size_; }
  // Runs fn(member) for every member 0 .. size - 1 and returns when all have; an exception
  // thrown by any member is rethrown here (the first one, by member order).
  template <class F>
  void run(F&& fn) {
    if (size_ == 1) {
      fn(0);
      return;
    }
    run_erased(&invoke<std::remove_reference_t<F>>, static_cast<void*>(&fn));
  }
  // Inside run(): waits until every member has reached it (a barrier). A function that calls
  // sync() must not throw before it, or the others wait for ever.
  void sync();
  std::uint64_t runs() const { return runs_; }

 private:
  template <class F>
  static void invoke(void* f, int member) {
    (*static_cast<F*>(f))(member);
  }
  void run_erased(void (*fn)(void*, int), void* ctx);
  void work(int member);

  int size_;
  std::vector<std::thread> threads_;
  std::vector<std::exception_ptr> errors_;
  void (*fn_)(void*, int) = nullptr;
  void* ctx_ = nullptr;
  bool stop_ = false;
  std::uint64_t runs_ = 0;
  alignas(64) std::atomic<std::uint32_t> epoch_{0};
  alignas(64) std::atomic<int> pending_{0};
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<std::uint32_t> barrier_{0};
};

// An optional team owned by value: a copy gets a team of its own of the same size (a simulation
// copied for a benchmark or a test runs on as many threads as the original).
class TeamHandle {
 public:
  TeamHandle() = default;
  explicit TeamHandle(int size) : team_(size > 1 ? std::make_unique<Team>(size) : nullptr) {}
  TeamHandle(const TeamHandle& o) : TeamHandle(o.size()) {}
  TeamHandle& operator=(const TeamHandle& o) {
    if (this != &o && o.size() != size()) *this = TeamHandle(o.size());
    return *this;
  }
  TeamHandle(TeamHandle&&) noexcept = default;
  TeamHandle& operator=(TeamHandle&&) noexcept = default;
  Team* get() const { return team_.get(); }
  int size() const { return team_ ? team_->size() : 1; }

 private:
  std::unique_ptr<Team> team_;
};

// The team's run and barrier, or the member 0 alone when there is no team.
template <class F>
void run_members(Team* team, F&& fn) {
  if (team)
    team->run(fn);
  else
    fn(0);
}
inline void sync_members(Team* team) {
  if (team) team->sync();
}
inline int members(const Team* team) { return team ? team->size() : 1; }

}  // namespace vibrochute
