// libFuzzer target for the case-file loader (config::load_case): any bytes as case.yaml.
// Expected outcomes: a CaseConfig, or ember::InputError. A crash, a sanitizer report, another
// exception (libFuzzer reports it as a deadly signal: std::terminate aborts), a hang (-timeout)
// or a leak is a finding.
//
// A case that loads must also survive its own resolved text: resolved_yaml() of it loads again
// to the same resolved text (case_config.hpp promises this; run logs and checkpoints rely on it).
// Files the seed cases name (meshes, restart files) are there as empty files, so that the loader
// goes past its existence checks; load_case opens none of them.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "config/case_config.hpp"
#include "core/error.hpp"
#include "fuzz_support.hpp"

namespace {

const std::filesystem::path& folder() {
  static const std::filesystem::path f = [] {
    const auto& w = ember::fuzz::work_folder("case_loader");
    for (const char* name : {"bed_with_tube.geo", "bed.geo", "square.msh", "packed.h5"}) {
      std::ofstream(w / name).put('\n');
    }
    return w;
  }();
  return f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = folder() / "case.yaml";
  ember::fuzz::write_input(file, data, size);
  std::string resolved;
  try {
    resolved = ember::config::resolved_yaml(ember::config::load_case(file));
  } catch (const ember::InputError&) {
    return 0;  // bad input, refused with a message: the expected outcome
  }
  const auto again = folder() / "resolved.yaml";
  std::ofstream(again, std::ios::binary | std::ios::trunc) << resolved;
  std::string resolved_again;
  try {
    resolved_again = ember::config::resolved_yaml(ember::config::load_case(again));
  } catch (const ember::InputError& e) {
    std::fprintf(stderr, "the resolved case is refused: %s\n--- resolved case ---\n%s", e.what(),
                 resolved.c_str());
    std::abort();
  }
  if (resolved_again != resolved) {
    std::fprintf(stderr,
                 "the resolved case does not load to itself\n--- first ---\n%s--- again ---\n%s",
                 resolved.c_str(), resolved_again.c_str());
    std::abort();
  }
  return 0;
}
