// SPDX-License-Identifier: MIT
// gain-region checkpoints (DIR/gain-region.checkpoint, which `quadcert gain-region --out DIR`
// resumes from): the bytes are written as the checkpoint of a scratch folder and read by
// read_gain_region_checkpoint with the options and configuration hash of the run that would
// resume, as the command does.
//
// The file ends with an FNV-1a 64 checksum that nearly every mutation breaks, so each input is
// read twice: as it is (the checksum and header checks), and with its last 8 bytes replaced by
// the checksum of the bytes before them (a file whose checksum matches: everything behind the
// checksum, down to the state decoder). The options are those of the configuration whose hash
// the file names, among the configurations of the seed checkpoints (fuzz/seed-corpora.sh);
// the first when it names none of them.
#include <cstring>
#include <vector>

#include "fuzz_support.h"
#include "quadcert/core/bytes.h"
#include "quadcert/report/gain_region_checkpoint.h"
#include "quadcert/report/gain_region_report.h"
#include "quadcert/scenario/gain_region_toml.h"

namespace {

struct Config {
  qc::GainRegionOptions options;
  std::string hash;
};

/// The configurations of the seed checkpoints: `quadcert gain-region --preset NAME --set ...`.
const std::vector<Config>& configs() {
  static const std::vector<Config> all = [] {
    const std::vector<std::pair<std::string, std::vector<std::string>>> runs = {
        {"eso-gains", {"resolution=4096", "max_depth=30"}},
        {"v1-ultimate-bound", {}},
    };
    std::vector<Config> out;
    for (const auto& [preset, sets] : runs) {
      Config c{qc::gain_region_preset(preset, sets), ""};
      c.options.validate();
      c.hash = qc::gain_region_config_hash(c.options);
      out.push_back(std::move(c));
    }
    return out;
  }();
  return all;
}

/// The configuration whose hash the file's second string is (the first if none).
const Config& config_named_by(const std::string& bytes) {
  try {
    qc::ByteReader r(bytes, "fuzz");
    (void)r.get_string();
    const std::string hash = r.get_string();
    for (const Config& c : configs())
      if (c.hash == hash) return c;
  } catch (const qc::InvalidInput&) {
  }
  return configs().front();
}

void read_as_checkpoint(const std::string& bytes) {
  const auto& dir = qc::fuzz::scratch_dir();
  qc::fuzz::write_file(qc::gain_region_checkpoint_path(dir), bytes);
  const Config& c = config_named_by(bytes);
  qc::fuzz::accept_or_reject(
      [&] { return qc::read_gain_region_checkpoint(dir, c.options, c.hash).has_value(); });
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)configs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes = qc::fuzz::text_of(data, size);
  read_as_checkpoint(bytes);
  if (size >= sizeof(std::uint64_t)) {
    std::string fixed = bytes;
    const std::size_t content = size - sizeof(std::uint64_t);
    const std::uint64_t sum = qc::fnv1a_64(std::string_view(fixed.data(), content));
    std::memcpy(fixed.data() + content, &sum, sizeof(sum));
    if (fixed != bytes) read_as_checkpoint(fixed);
  }
  return 0;
}
