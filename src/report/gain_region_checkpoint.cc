// SPDX-License-Identifier: MIT
#include "report/gain_region_checkpoint.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "certify/checkpoint_codec.h"
#include "core/bytes.h"
#include "core/error.h"
#include "core/interrupt.h"

namespace qc {

namespace fs = std::filesystem;

namespace {
/// First bytes of a checkpoint file, "QCGRCKPT" (format version 1).
constexpr char kCheckpointMagic[] = "QCGRCKPT1";
}  // namespace

fs::path gain_region_checkpoint_path(const fs::path& dir) { return dir / "gain-region.checkpoint"; }

void write_gain_region_checkpoint(const fs::path& dir, const std::string& config_hash,
                                  const std::vector<const RegionState*>& states) {
  ByteWriter w;
  w.put_string(kCheckpointMagic);
  w.put_string(config_hash);
  w.put_string(QUADCERT_VERSION);
  w.put_string(encode_gain_region_state(states));
  const fs::path path = gain_region_checkpoint_path(dir);
  fs::create_directories(dir);
  TemporaryFile tmp(path);  // removed by its destructor unless committed
  {
    std::ofstream out(tmp.path(), std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot open " + tmp.path().string() + " for writing");
    out.write(w.bytes().data(), static_cast<std::streamsize>(w.bytes().size()));
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.path().string());
  }
  tmp.commit();  // not noted in the manifest: the next run into DIR must find it
}

std::optional<GainRegionState> read_gain_region_checkpoint(const fs::path& dir,
                                                           const GainRegionOptions& options,
                                                           const std::string& config_hash) {
  const fs::path path = gain_region_checkpoint_path(dir);
  std::error_code ec;
  if (!fs::exists(path, ec)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in) throw InvalidInput("checkpoint " + path.string() + " cannot be read");
  const std::string bytes = ss.str();
  const std::string what = "checkpoint " + path.string();
  const std::string fix = ": it is never mixed in; remove it to start afresh, or use another --out";
  ByteReader r(bytes, what);
  if (bytes.size() < sizeof(std::uint64_t) || r.get_string() != kCheckpointMagic) {
    throw InvalidInput(what + " is not a gain-region checkpoint" + fix);
  }
  const std::string stored_hash = r.get_string();
  const std::string version = r.get_string();
  if (stored_hash != config_hash) {
    throw InvalidInput(what + " belongs to another configuration (config_hash " + stored_hash +
                       ", this run's is " + config_hash + ")" + fix);
  }
  if (version != QUADCERT_VERSION) {
    throw InvalidInput(what + " was written by quadcert " + version + ", this is " +
                       QUADCERT_VERSION + fix);
  }
  const std::string state = r.get_string();
  if (!r.at_end()) r.fail();
  return decode_gain_region_state(state, what, options);
}

bool remove_gain_region_checkpoint(const fs::path& dir) {
  std::error_code ec;
  return fs::remove(gain_region_checkpoint_path(dir), ec);
}

}  // namespace qc
