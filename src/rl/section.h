// Section: one algorithm's settings (its config struct: PpoConfig, HerConfig, ...) held by
// value behind a type-erased handle, so that AgentConfig can carry the section of every
// registered algorithm (rl/algorithm.h) without naming any of them. Copying a Section copies
// the struct; two Sections are equal when they hold the same type with equal values.
//
// No libtorch here: non-RL code may include this header.
#pragma once

#include <memory>
#include <typeinfo>
#include <utility>

#include "base/error.h"

namespace lfgen::rl {

class Section {
 public:
  Section() = default;
  template <class C>
  explicit Section(C value) : held_(std::make_unique<Held<C>>(std::move(value))) {}
  Section(const Section& other) : held_(other.held_ ? other.held_->clone() : nullptr) {}
  Section& operator=(const Section& other) {
    if (this != &other) held_ = other.held_ ? other.held_->clone() : nullptr;
    return *this;
  }
  Section(Section&&) noexcept = default;
  Section& operator=(Section&&) noexcept = default;
  ~Section() = default;

  // The struct held; C must be the type it was made with (an internal invariant).
  template <class C>
  C& as() {
    auto* h = dynamic_cast<Held<C>*>(held_.get());
    LFGEN_CHECK(h != nullptr);
    return h->value;
  }
  template <class C>
  const C& as() const {
    const auto* h = dynamic_cast<const Held<C>*>(held_.get());
    LFGEN_CHECK(h != nullptr);
    return h->value;
  }

  bool operator==(const Section& other) const {
    if (!held_ || !other.held_) return !held_ && !other.held_;
    return held_->equals(*other.held_);
  }

 private:
  struct Base {
    virtual ~Base() = default;
    virtual std::unique_ptr<Base> clone() const = 0;
    virtual bool equals(const Base& other) const = 0;
  };
  template <class C>
  struct Held final : Base {
    explicit Held(C v) : value(std::move(v)) {}
    std::unique_ptr<Base> clone() const override { return std::make_unique<Held>(value); }
    bool equals(const Base& other) const override {
      const auto* o = dynamic_cast<const Held*>(&other);
      return o != nullptr && o->value == value;
    }
    C value;
  };
  std::unique_ptr<Base> held_;
};

}  // namespace lfgen::rl
