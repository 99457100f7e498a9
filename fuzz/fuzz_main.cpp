// The libFuzzer program: one executable for every harness of harnesses.h
// (CGAL makes each translation unit slow to compile), the harness named by
// the environment: DAQM_FUZZ_HARNESS=obj daqm_fuzz fuzz/corpus/obj.
#include "harnesses.h"

#include <cstdio>
#include <cstdlib>

namespace {
const daqm_fuzz::Harness* chosen = nullptr;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* name = std::getenv("DAQM_FUZZ_HARNESS");
  const auto& all = daqm_fuzz::harnesses();
  const auto found = name ? all.find(name) : all.end();
  if (found == all.end()) {
    std::fprintf(stderr, "daqm_fuzz: set DAQM_FUZZ_HARNESS to one of:");
    for (const auto& [n, h] : all) std::fprintf(stderr, " %s", n.c_str());
    std::fprintf(stderr, "\n");
    std::exit(2);
  }
  chosen = &found->second;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (*chosen)(data, size);
  return 0;
}
