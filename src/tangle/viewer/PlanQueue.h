#pragma once
/// \file
/// \brief The server's admission of plan requests: one plans, `max_waiting` more may wait
///        behind it, any beyond that is refused at once (the server answers 503).

#include <atomic>
#include <cstddef>
#include <optional>

namespace tangle::viewer {

class PlanQueue {
 public:
  explicit PlanQueue(std::size_t max_waiting) : capacity_(static_cast<long>(max_waiting) + 1) {}

  /// \brief A place in the queue (running or waiting) while it lives.
  class Ticket {
   public:
    explicit Ticket(std::atomic<long>& count) : count_(&count) {}
    Ticket(Ticket&& other) noexcept : count_(other.count_) { other.count_ = nullptr; }
    Ticket(const Ticket&) = delete;
    Ticket& operator=(const Ticket&) = delete;
    Ticket& operator=(Ticket&&) = delete;
    ~Ticket() {
      if (count_) --*count_;
    }

   private:
    std::atomic<long>* count_;
  };

  /// \brief A ticket, or nothing when one plans and `max_waiting` wait already.
  [[nodiscard]] std::optional<Ticket> admit() {
    if (++count_ > capacity_) {
      --count_;
      return std::nullopt;
    }
    return std::optional<Ticket>(std::in_place, count_);
  }
  /// \brief Requests holding a ticket: the running one and those waiting.
  [[nodiscard]] long inQueue() const { return count_.load(); }

 private:
  long capacity_;
  std::atomic<long> count_{0};
};

}  // namespace tangle::viewer
