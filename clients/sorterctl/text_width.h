// Display width of UTF-8 text, counted in code points (one column each); enough for the
// labels, material names and progress details sorterctl prints.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace sorter::cli {

std::size_t DisplayWidth(std::string_view text);

// The longest prefix of `text` that is at most `columns` wide; never splits a code point.
std::string TruncateToWidth(std::string_view text, std::size_t columns);

}  // namespace sorter::cli
