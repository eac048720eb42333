// Where sorterctl writes: results to `out`, progress and errors to `err`.
#pragma once

#include <cstddef>
#include <ostream>

namespace sorter::cli {

struct Console {
  std::ostream& out;
  std::ostream& err;
  bool err_is_tty = false;     // redraw the progress line in place
  std::size_t err_width = 80;  // columns of the terminal behind err
};

// std::cout and std::cerr, with isatty(stderr) and its width (TIOCGWINSZ, else $COLUMNS,
// else 80).
Console StdConsole();

}  // namespace sorter::cli
