// SPDX-License-Identifier: MIT
#include "npy_header.hpp"

#include <fmt/format.h>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace fuzzyq::detail {

namespace {

class Scanner {
 public:
  explicit Scanner(std::string_view text) : text_(text) {}

  [[noreturn]] void fail(std::string_view what) const {
    throw std::invalid_argument(fmt::format("header byte {}: {}", at_, what));
  }
  void skip_spaces() {
    while (at_ < text_.size() && (text_[at_] == ' ' || text_[at_] == '\t')) ++at_;
  }
  [[nodiscard]] bool peek(char c) {
    skip_spaces();
    return at_ < text_.size() && text_[at_] == c;
  }
  void expect(char c) {
    if (!peek(c)) fail(fmt::format("expected '{}'", c));
    ++at_;
  }
  // A quoted string without escapes.
  std::string string() {
    skip_spaces();
    if (at_ >= text_.size() || (text_[at_] != '\'' && text_[at_] != '"')) fail("expected a string");
    const char quote = text_[at_++];
    const std::size_t begin = at_;
    while (at_ < text_.size() && text_[at_] != quote) {
      const auto c = static_cast<unsigned char>(text_[at_]);
      if (c == '\\' || c < 0x20 || c > 0x7e) fail("strings must be plain printable ASCII");
      ++at_;
    }
    if (at_ >= text_.size()) fail("unterminated string");
    return std::string(text_.substr(begin, at_++ - begin));
  }
  bool boolean() {
    skip_spaces();
    if (text_.substr(at_, 4) == "True") {
      at_ += 4;
      return true;
    }
    if (text_.substr(at_, 5) == "False") {
      at_ += 5;
      return false;
    }
    fail("expected True or False");
  }
  std::size_t integer() {
    skip_spaces();
    const std::size_t begin = at_;
    std::uint64_t v = 0;
    while (at_ < text_.size() && text_[at_] >= '0' && text_[at_] <= '9') {
      const auto digit = static_cast<std::uint64_t>(text_[at_] - '0');
      if (v > (std::numeric_limits<std::uint64_t>::max() - digit) / 10) fail("dimension too large");
      v = v * 10 + digit;
      ++at_;
    }
    if (at_ == begin) fail("expected a non-negative integer dimension");
    if (at_ - begin > 1 && text_[begin] == '0') fail("a dimension with a leading zero");
    return static_cast<std::size_t>(v);
  }
  // A tuple of integers: (), (n,), (n, m), (n, m,) ... but not (n), which Python reads as n.
  std::vector<std::size_t> shape() {
    expect('(');
    std::vector<std::size_t> dims;
    bool comma = false;
    while (!peek(')')) {
      if (dims.size() >= 64) fail("more than 64 dimensions");
      dims.push_back(integer());
      comma = peek(',');
      if (!comma) break;
      ++at_;
    }
    expect(')');
    if (dims.size() == 1 && !comma) fail("'shape' is (n) without a comma: not a tuple");
    return dims;
  }
  // Only spaces and the closing newline may follow the dict.
  void end() {
    skip_spaces();
    if (at_ < text_.size() && text_[at_] == '\n') ++at_;
    skip_spaces();
    if (at_ != text_.size()) fail("unexpected text after the header's dict");
  }

 private:
  std::string_view text_;
  std::size_t at_ = 0;
};

}  // namespace

NpyHeader parse_npy_header(std::string_view header) {
  if (header.size() > kMaxNpyHeader) {
    throw std::invalid_argument(fmt::format("the header has {} bytes, more than the {} NumPy reads",
                                            header.size(), kMaxNpyHeader));
  }
  Scanner s(header);
  NpyHeader h;
  bool descr = false, fortran = false, shape = false;
  s.expect('{');
  while (!s.peek('}')) {
    const std::string key = s.string();
    s.expect(':');
    const auto once = [&](bool& seen) {
      if (seen) s.fail(fmt::format("key '{}' appears twice", key));
      seen = true;
    };
    if (key == "descr") {
      once(descr);
      h.descr = s.string();
    } else if (key == "fortran_order") {
      once(fortran);
      h.fortran_order = s.boolean();
    } else if (key == "shape") {
      once(shape);
      h.shape = s.shape();
    } else {
      s.fail(
          fmt::format("unknown key '{}' (a .npy header has descr, fortran_order and shape)", key));
    }
    if (!s.peek(',')) break;
    s.expect(',');
  }
  s.expect('}');
  s.end();
  if (!descr || !fortran || !shape) {
    throw std::invalid_argument(fmt::format("the header lacks '{}'", !descr     ? "descr"
                                                                     : !fortran ? "fortran_order"
                                                                                : "shape"));
  }
  return h;
}

}  // namespace fuzzyq::detail
