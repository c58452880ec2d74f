// SPDX-License-Identifier: MIT
/// @file
/// @brief Task: the callable an Executor runs, held without a heap
///        allocation when it is small.
///
/// A virtual-time run schedules a few million tasks per scenario minute;
/// std::function allocates for every lambda that captures more than two
/// pointers, and that allocation (and its free) was the largest single cost
/// of a replay. A Task keeps a callable of up to kInlineBytes in place and
/// only larger ones (a captured string or vector) on the heap. It is
/// move-only: a scheduled task runs once, and nothing needs a copy.
#pragma once

#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>

namespace director {

class Task {
 public:
  /// Room for six pointers: `[this, k, scheduled]`, `[&s, &rx]`, a
  /// shared_ptr and an index all fit.
  static constexpr std::size_t kInlineBytes = 48;

  Task() noexcept = default;
  Task(std::nullptr_t) noexcept {}  // NOLINT(google-explicit-constructor): like std::function

  template <typename F, typename D = std::decay_t<F>,
            typename = std::enable_if_t<!std::is_same_v<D, Task> && std::is_invocable_r_v<void, D&>>>
  Task(F&& f) {  // NOLINT(google-explicit-constructor): lambdas convert, as to std::function
    if constexpr (fitsInline<D>()) {
      ::new (static_cast<void*>(storage_)) D(std::forward<F>(f));
      ops_ = &inlineOps<D>;
    } else {
      *reinterpret_cast<D**>(storage_) = new D(std::forward<F>(f));
      ops_ = &heapOps<D>;
    }
  }

  Task(Task&& other) noexcept { moveFrom(other); }
  Task& operator=(Task&& other) noexcept {
    if (this != &other) {
      reset();
      moveFrom(other);
    }
    return *this;
  }
  Task& operator=(std::nullptr_t) noexcept {
    reset();
    return *this;
  }
  Task(const Task&) = delete;
  Task& operator=(const Task&) = delete;
  ~Task() { reset(); }

  /// Runs the callable (precondition: not empty).
  void operator()() { ops_->invoke(storage_); }
  explicit operator bool() const noexcept { return ops_ != nullptr; }
  /// Destroys the callable (and what it captured) now.
  void reset() noexcept {
    if (ops_) {
      const Ops* ops = ops_;
      ops_ = nullptr;
      ops->destroy(storage_);
    }
  }
  /// True when the callable lives in place (for tests and benchmarks).
  [[nodiscard]] bool isInline() const noexcept { return ops_ && ops_->inlined; }

 private:
  struct Ops {
    void (*invoke)(void* storage);
    void (*move)(void* from, void* to) noexcept;  ///< move-construct into `to`, destroy `from`
    void (*destroy)(void* storage) noexcept;
    bool inlined;
  };

  template <typename D>
  static constexpr bool fitsInline() {
    return sizeof(D) <= kInlineBytes && alignof(D) <= alignof(std::max_align_t) &&
           std::is_nothrow_move_constructible_v<D>;
  }

  template <typename D>
  static constexpr Ops inlineOps{
      [](void* s) { (*std::launder(static_cast<D*>(s)))(); },
      [](void* from, void* to) noexcept {
        D* f = std::launder(static_cast<D*>(from));
        ::new (to) D(std::move(*f));
        f->~D();
      },
      [](void* s) noexcept { std::launder(static_cast<D*>(s))->~D(); }, true};

  template <typename D>
  static constexpr Ops heapOps{
      [](void* s) { (**static_cast<D**>(s))(); },
      [](void* from, void* to) noexcept { *static_cast<D**>(to) = *static_cast<D**>(from); },
      [](void* s) noexcept { delete *static_cast<D**>(s); }, false};

  void moveFrom(Task& other) noexcept {
    if (other.ops_) {
      other.ops_->move(other.storage_, storage_);
      ops_ = std::exchange(other.ops_, nullptr);
    }
  }

  alignas(std::max_align_t) unsigned char storage_[kInlineBytes];
  const Ops* ops_ = nullptr;
};

}  // namespace director
