#pragma once
// Result<T>: a value or an Error naming where bad input was found (STYLE.md, Errors).

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace kinframe {

/// What went wrong with some input: file, 1-based line and column (0 = unknown),
/// what was expected and what was found, or a free message.
struct Error {
    std::string file;
    int line = 0;
    int column = 0;
    std::string expected;
    std::string found;
    std::string message;

    /// "file:line:column: expected X, found Y" (or the message), for users.
    [[nodiscard]] std::string str() const;
};

/// Makes an Error with only a message (and optionally the file it concerns).
Error makeError(std::string message, std::string file = {});

template <class T> class [[nodiscard]] Result {
  public:
    Result(T value) : m_v(std::move(value)) {}     // NOLINT(google-explicit-constructor)
    Result(Error error) : m_v(std::move(error)) {} // NOLINT(google-explicit-constructor)

    [[nodiscard]] bool ok() const { return m_v.index() == 0; }
    explicit operator bool() const { return ok(); }

    /// The value; throws std::logic_error when this holds an error (a programming error).
    T& value() & {
        check();
        return std::get<0>(m_v);
    }
    const T& value() const& {
        check();
        return std::get<0>(m_v);
    }
    T&& value() && {
        check();
        return std::get<0>(std::move(m_v));
    }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }

    /// The error; throws std::logic_error when this holds a value.
    [[nodiscard]] const Error& error() const {
        if (ok()) {
            throw std::logic_error("Result::error() called on a value");
        }
        return std::get<1>(m_v);
    }

  private:
    void check() const {
        if (!ok()) {
            throw std::logic_error("Result::value() called on an error: " + std::get<1>(m_v).str());
        }
    }
    std::variant<T, Error> m_v;
};

/// Result of an operation that yields no value.
struct Ok {};
using Status = Result<Ok>;

} // namespace kinframe
