#pragma once
/// \file
/// Strong integer ids: a Büchi state id and a triangle id are different types, so they cannot
/// be swapped by mistake, yet they cost one integer and index vectors directly through
/// `index()`.

#include <compare>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <ostream>

namespace tlmp::core {

template <class Tag, class Rep = std::uint32_t>
class StrongId {
 public:
  using rep_type = Rep;
  constexpr StrongId() = default;
  constexpr explicit StrongId(Rep value) : value_(value) {}
  /// The raw value.
  constexpr Rep value() const { return value_; }
  /// The value as a vector index.
  constexpr std::size_t index() const { return static_cast<std::size_t>(value_); }
  friend constexpr auto operator<=>(StrongId, StrongId) = default;
  friend std::ostream& operator<<(std::ostream& out, StrongId id) { return out << id.value_; }

 private:
  Rep value_ = 0;
};

}  // namespace tlmp::core

template <class Tag, class Rep>
struct std::hash<tlmp::core::StrongId<Tag, Rep>> {
  std::size_t operator()(tlmp::core::StrongId<Tag, Rep> id) const noexcept {
    return std::hash<Rep>{}(id.value());
  }
};
