// `ember run`: fill or read the bed, step it, and write what the case asks for.
#pragma once

#include <filesystem>

#include "app/case_setup.hpp"

namespace ember::app {

struct RunOptions {
  std::filesystem::path output;
  bool overwrite = false;
};

// Returns the process exit code (0); throws ember::InputError / ember::RunError on failure.
int run_case(const CaseSetup& setup, const RunOptions& options);

}  // namespace ember::app
