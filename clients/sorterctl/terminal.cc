#include "clients/sorterctl/terminal.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <string>

namespace sorter::cli {

Console StdConsole() {
  Console console{std::cout, std::cerr};
  console.err_is_tty = isatty(STDERR_FILENO) == 1;
  winsize ws{};
  if (console.err_is_tty && ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) {
    console.err_width = ws.ws_col;
  } else if (const char* columns = std::getenv("COLUMNS")) {
    const long n = std::strtol(columns, nullptr, 10);
    if (n > 0) console.err_width = static_cast<std::size_t>(n);
  }
  return console;
}

}  // namespace sorter::cli
