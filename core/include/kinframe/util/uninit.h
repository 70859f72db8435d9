#pragma once
// Vectors whose elements are default-initialised, not value-initialised: resize() leaves
// doubles as they are instead of zeroing them, for buffers that are written whole right after
// (the zeroing of a trial's streams was a few percent of its preparation).

#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace kinframe {

template <class T> class DefaultInitAllocator : public std::allocator<T> {
  public:
    template <class U> struct rebind { using other = DefaultInitAllocator<U>; };
    using std::allocator<T>::allocator;
    DefaultInitAllocator() = default;
    template <class U>
    DefaultInitAllocator(const DefaultInitAllocator<U>& other) noexcept // NOLINT
        : std::allocator<T>(other) {}
    /// Default-initialises (nothing for a double).
    template <class U> void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
        ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... Args> void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};

/// A vector of T whose resize() does not initialise the new elements.
template <class T> using UninitVector = std::vector<T, DefaultInitAllocator<T>>;

} // namespace kinframe
