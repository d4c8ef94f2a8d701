// SPDX-License-Identifier: MIT
#include "quadcert/report/gain_region_checkpoint.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "quadcert/certify/checkpoint_codec.h"
#include "quadcert/core/bytes.h"
#include "quadcert/core/error.h"
#include "quadcert/core/interrupt.h"

namespace qc {

namespace fs = std::filesystem;

namespace {
/// First bytes of a checkpoint file: "QCGRCKPT" and the format version. Format 2 (this one)
/// ends with the FNV-1a 64 checksum (core/bytes.h) of every byte before it; format 1 had no
/// checksum, so a damaged format-1 file could be read as another state.
constexpr char kCheckpointMagic[] = "QCGRCKPT2";
/// The magic of format 1, recognised only to refuse it with a clear message.
constexpr char kCheckpointMagicV1[] = "QCGRCKPT1";
/// Bytes of the checksum trailer.
constexpr std::size_t kChecksumBytes = sizeof(std::uint64_t);
/// What a damaged or unreadable checkpoint tells the user to do.
std::string remedy(const fs::path& path) {
  return ": it is never mixed in; delete it (rm " + path.string() +
         ") and rerun the command, or rerun with --restart, or use another --out";
}
}  // namespace

fs::path gain_region_checkpoint_path(const fs::path& dir) { return dir / "gain-region.checkpoint"; }

void write_gain_region_checkpoint(const fs::path& dir, const std::string& config_hash,
                                  const std::vector<const RegionState*>& states) {
  ByteWriter w;
  w.put_string(kCheckpointMagic);
  w.put_string(config_hash);
  w.put_string(QUADCERT_VERSION);
  w.put_string(encode_gain_region_state(states));
  w.put<std::uint64_t>(fnv1a_64(w.bytes()));  // the trailer: checksum of all bytes before it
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
  const std::string fix = remedy(path);
  std::string magic;
  try {
    ByteReader head(bytes, what);
    magic = head.get_string();
  } catch (const InvalidInput&) {
    magic.clear();  // too short for a magic: not a checkpoint
  }
  if (magic == kCheckpointMagicV1) {
    throw InvalidInput(what + " is in checkpoint format 1 (a quadcert before the checksum); " +
                       "this quadcert reads format 2 only" + fix);
  }
  if (magic != kCheckpointMagic || bytes.size() < kChecksumBytes) {
    throw InvalidInput(what + " is not a gain-region checkpoint" + fix);
  }
  const std::string_view content(bytes.data(), bytes.size() - kChecksumBytes);
  std::uint64_t stored_sum = 0;
  std::memcpy(&stored_sum, bytes.data() + content.size(), kChecksumBytes);
  if (stored_sum != fnv1a_64(content)) {
    throw InvalidInput(what +
                       " is damaged (its FNV-1a 64 checksum does not match its content: "
                       "changed, truncated or extended since it was written)" +
                       fix);
  }
  try {
    const std::string body(content);
    ByteReader r(body, what);
    (void)r.get_string();  // the magic, checked above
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
  } catch (const InvalidInput& e) {
    const std::string message = e.what();
    if (message.find(fix) != std::string::npos) throw;
    throw InvalidInput(message + fix);  // a damaged record (ByteReader::fail)
  }
}

bool remove_gain_region_checkpoint(const fs::path& dir) {
  std::error_code ec;
  return fs::remove(gain_region_checkpoint_path(dir), ec);
}

std::vector<fs::path> remove_stale_checkpoint_temporaries(const fs::path& dir) {
  // TemporaryFile's name for the checkpoint, without the PID[.N] that follows.
  const std::string prefix = "." + gain_region_checkpoint_path(dir).filename().string() + ".tmp.";
  std::vector<fs::path> removed;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0 || !it->is_regular_file(ec)) continue;
    const std::string rest = name.substr(prefix.size());  // "PID" or "PID.N"
    const std::string pid_text = rest.substr(0, rest.find('.'));
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos ||
        pid_text.size() > std::numeric_limits<pid_t>::digits10) {
      continue;  // not a name TemporaryFile makes
    }
    const auto pid = static_cast<pid_t>(std::stoll(pid_text));
    // kill(pid, 0) sends nothing: ESRCH says no such process (EPERM: one of another user).
    const bool dead = pid > 0 && pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH;
    if (!dead) continue;
    std::error_code rm;
    if (fs::remove(it->path(), rm)) removed.push_back(it->path());
  }
  return removed;
}

}  // namespace qc
