// Internal to plexus_reflect: the position inside a sample that an error message names, kept as a
// stack while walking a type, and spelled only when an error needs it, as field paths are
// ("plexus::msg::Scalar.header.seq", "test::Grid.cells[2][0]").
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "reflect/type.h"

namespace plexus::reflect::detail {

class ValuePath {
 public:
  // Pops its segment when it goes out of scope.
  class [[nodiscard]] Segment {
   public:
    explicit Segment(ValuePath& path) : path_(path) {}
    ~Segment() { path_.segments_.pop_back(); }
    Segment(const Segment&) = delete;
    Segment& operator=(const Segment&) = delete;

   private:
    ValuePath& path_;
  };

  explicit ValuePath(const Type& root) : root_(root) {}

  Segment Member(const std::string& name) {
    segments_.push_back({&name, 0});
    return Segment(*this);
  }
  Segment Index(std::size_t index) {
    segments_.push_back({nullptr, index});
    return Segment(*this);
  }

  std::string ToString() const {
    std::string text = root_.name;
    for (const Entry& entry : segments_) {
      if (entry.member != nullptr) {
        text += '.';
        text += *entry.member;
      } else {
        text += '[' + std::to_string(entry.index) + ']';
      }
    }
    return text;
  }

 private:
  struct Entry {
    const std::string* member;  // nullptr for an index
    std::size_t index;
  };

  const Type& root_;
  std::vector<Entry> segments_;
};

}  // namespace plexus::reflect::detail
