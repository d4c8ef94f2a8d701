// SPDX-License-Identifier: MIT
// disturbance.csv (`quadcert simulate --disturbance-file CSV`): the bytes are the file's text,
// read by parse_disturbance_series_csv (what load_disturbance_series_csv calls after reading
// the file) at the paper's T = 1 ms. An accepted series must also survive the documented exact
// round trip: writing it and reading it back gives the same numbers.
#include "fuzz_support.h"
#include "quadcert/scenario/disturbance_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr double kSamplePeriod = 0.001;  // paper-sim's T
  const std::string text = qc::fuzz::text_of(data, size);
  const auto series = qc::fuzz::accept_or_reject(
      [&] { return qc::parse_disturbance_series_csv(text, kSamplePeriod, "fuzz.csv"); });
  if (!series) return 0;
  try {
    const qc::DisturbanceSeries back = qc::parse_disturbance_series_csv(
        qc::disturbance_series_csv(*series), kSamplePeriod, "round-trip.csv");
    if (back.force_N != series->force_N || back.torque_Nm != series->torque_Nm) {
      qc::fuzz::finding("disturbance.csv round trip changed a value");
    }
  } catch (const std::exception& e) {
    qc::fuzz::finding(std::string("an accepted disturbance.csv does not round-trip: ") + e.what());
  }
  return 0;
}
