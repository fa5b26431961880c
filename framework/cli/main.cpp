// astromic command line: config -> plugins -> assembled problem -> solver ->
// results -> plots. Exit codes: 0 success, 1 analysis failed, 2 usage or
// config error.
#include <exception>
#include <iostream>

#include "cli/commands.hpp"

int main(int argc, char** argv) {
  try {
    return astromic::cli::dispatch(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "astromic: internal error: " << e.what() << "\n";
    return 1;
  }
}
