// SPDX-License-Identifier: MIT
// gain-region configs (`quadcert gain-region --config FILE`): the bytes are the file's text,
// read by parse_gain_region_config (what load_gain_region_config calls after reading the file),
// validated and hashed as the command does before any work.
#include "fuzz_support.h"
#include "quadcert/report/gain_region_report.h"
#include "quadcert/scenario/gain_region_toml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = qc::fuzz::text_of(data, size);
  qc::fuzz::accept_or_reject([&] {
    qc::GainRegionOptions options = qc::parse_gain_region_config(text, "fuzz.toml");
    options.validate();
    return qc::gain_region_config_hash(options);
  });
  return 0;
}
