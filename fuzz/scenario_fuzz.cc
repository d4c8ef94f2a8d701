// SPDX-License-Identifier: MIT
// Scenario files (`quadcert simulate --scenario FILE`, the scenario of the other subcommands):
// the bytes are the file's text, read by parse_scenario (what load_scenario calls after reading
// the file) and validated as simulate does. An accepted scenario must also survive the
// documented round trip: parse_scenario(scenario_to_toml(s)) writes back the same text.
#include "fuzz_support.h"
#include "quadcert/scenario/scenario_toml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = qc::fuzz::text_of(data, size);
  const auto scenario = qc::fuzz::accept_or_reject([&] {
    qc::Scenario s = qc::parse_scenario(text, "fuzz.toml");
    s.validate();
    return s;
  });
  if (!scenario) return 0;
  std::string written;
  try {
    written = qc::scenario_to_toml(*scenario);
    const qc::Scenario back = qc::parse_scenario(written, "round-trip.toml");
    if (qc::scenario_to_toml(back) != written) {
      qc::fuzz::finding("scenario round trip changed the scenario:\n" + written);
    }
  } catch (const std::exception& e) {
    qc::fuzz::finding(std::string("an accepted scenario does not round-trip: ") + e.what() + "\n" +
                      written);
  }
  return 0;
}
