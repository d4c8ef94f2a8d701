// SPDX-License-Identifier: MIT
// reach specifications (`quadcert reach --spec FILE`): the bytes are the file's text, read by
// parse_reach_spec (what load_reach_spec calls after reading the file) and validated with the
// run's settings as the command does (ranges reported at the key's place).
#include "fuzz_support.h"
#include "quadcert/scenario/reach_spec_toml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = qc::fuzz::text_of(data, size);
  qc::fuzz::accept_or_reject([&] {
    const qc::ReachSpecFile spec = qc::parse_reach_spec(text, "fuzz.toml");
    qc::ArchQuadReachOptions options;
    options.requirements = spec.requirements;
    try {
      options.validate();
    } catch (const qc::InvalidInput& e) {
      throw qc::spec_range_error(e, spec);
    }
    for (const auto& q : spec.requirements) (void)q.text();
    return true;
  });
  return 0;
}
