// SPDX-License-Identifier: MIT
// estimator-bench configs (`quadcert estimator-bench --config FILE`): the bytes are the file's
// text, read by parse_bench_config (what load_bench_config calls after reading the file) and
// validated as the command does.
#include "fuzz_support.h"
#include "quadcert/scenario/estimator_bench_toml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = qc::fuzz::text_of(data, size);
  qc::fuzz::accept_or_reject([&] {
    qc::EstimatorBenchOptions options = qc::parse_bench_config(text, "fuzz.toml");
    options.validate();
    return true;
  });
  return 0;
}
