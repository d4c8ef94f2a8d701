// SPDX-License-Identifier: MIT
#include "quadcert/report/gain_region_checkpoint.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../support/cli_run.h"
#include "quadcert/certify/checkpoint_codec.h"
#include "quadcert/core/bytes.h"
#include "quadcert/core/error.h"
#include "quadcert/report/atomic_file.h"
#include "quadcert/report/gain_region_report.h"
#include "quadcert/report/output_folder.h"
#include "quadcert/scenario/gain_region_toml.h"

namespace qc {
namespace {

namespace fs = std::filesystem;

/// A state of the eso-gains preset: its first condition finished with one certified leaf
/// covering the lower half of β1, its second started with one box left.
GainRegionState sample_state(const GainRegionOptions& o) {
  GainRegionState g;
  std::vector<Interval> box;
  for (const auto& p : o.parameters) box.emplace_back(p.lo, p.hi);
  RegionState done;
  RegionLeaf leaf;
  leaf.box = box;
  leaf.box[0] = Interval(o.parameters[0].lo, 0.5 * (o.parameters[0].lo + o.parameters[0].hi));
  leaf.depth = 1;
  leaf.decision.verdict = Verdict::kCertified;
  leaf.decision.margins = {Interval(1.0, 2.0)};
  leaf.decision.worst_margin_lo = 1.0;
  done.leaves.push_back(leaf);
  done.boxes_evaluated = 3;
  RegionState started;
  started.level = {{box, 0}};
  g.conditions = {done, started};
  return g;
}

TEST(GainRegionCheckpointTest, RoundTripsTheStateOfTheSameConfiguration) {
  const test::TempDir tmp("qc_ckpt_");
  const GainRegionOptions o = gain_region_preset("eso-gains", {});
  const GainRegionState g = sample_state(o);
  const std::string hash = gain_region_config_hash(o);
  write_gain_region_checkpoint(tmp.path(), hash, {&g.conditions[0], &g.conditions[1]});
  const auto back = read_gain_region_checkpoint(tmp.path(), o, hash);
  ASSERT_TRUE(back.has_value());
  ASSERT_EQ(back->conditions.size(), 2u);
  EXPECT_TRUE(back->conditions[0].finished());
  EXPECT_EQ(back->conditions[0].boxes_evaluated, 3);
  EXPECT_DOUBLE_EQ(back->conditions[0].certified_volume, 0.5);  // half of β1, all of β2
  EXPECT_EQ(back->conditions[1].pending_boxes(), 1u);
  EXPECT_TRUE(remove_gain_region_checkpoint(tmp.path()));
  EXPECT_FALSE(read_gain_region_checkpoint(tmp.path(), o, hash).has_value());
}

TEST(GainRegionCheckpointTest, RefusesTheCheckpointOfAnotherConfiguration) {
  const test::TempDir tmp("qc_ckpt_");
  const GainRegionOptions o = gain_region_preset("eso-gains", {});
  const GainRegionOptions other = gain_region_preset("eso-gains", {"resolution=64"});
  const GainRegionState g = sample_state(o);
  write_gain_region_checkpoint(tmp.path(), gain_region_config_hash(other), {&g.conditions[0]});
  EXPECT_THROW(read_gain_region_checkpoint(tmp.path(), o, gain_region_config_hash(o)),
               InvalidInput);
}

TEST(GainRegionCheckpointTest, IsNotListedInTheManifestSoANewRunIntoTheFolderKeepsIt) {
  const test::TempDir tmp("qc_ckpt_");
  const GainRegionOptions o = gain_region_preset("eso-gains", {});
  const GainRegionState g = sample_state(o);
  {
    const OutputFolder folder(tmp.path());
    write_file_atomic(tmp.path() / "region.json", "{}");
    write_gain_region_checkpoint(tmp.path(), "h", {&g.conditions[0]});
  }
  { const OutputFolder again(tmp.path()); }  // removes what the first run listed
  EXPECT_FALSE(fs::exists(tmp.path() / "region.json"));
  EXPECT_TRUE(fs::exists(gain_region_checkpoint_path(tmp.path())));
}

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void put_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

/// The message with which reading DIR's checkpoint fails ("" when it is read).
std::string read_error(const fs::path& dir, const GainRegionOptions& o, const std::string& hash) {
  try {
    (void)read_gain_region_checkpoint(dir, o, hash);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(GainRegionCheckpointTest, RefusesADamagedCheckpointWhateverByteChanged) {
  const test::TempDir tmp("qc_ckpt_");
  const GainRegionOptions o = gain_region_preset("eso-gains", {});
  const GainRegionState g = sample_state(o);
  const std::string hash = gain_region_config_hash(o);
  write_gain_region_checkpoint(tmp.path(), hash, {&g.conditions[0], &g.conditions[1]});
  const fs::path ck = gain_region_checkpoint_path(tmp.path());
  const std::string intact = file_bytes(ck);
  ASSERT_EQ(read_error(tmp.path(), o, hash), "");
  for (std::size_t i = 0; i < intact.size(); ++i) {  // every byte, one at a time
    std::string damaged = intact;
    damaged[i] = char(~damaged[i]);
    put_bytes(ck, damaged);
    const std::string e = read_error(tmp.path(), o, hash);
    ASSERT_NE(e, "") << "byte " << i << " flipped was accepted";
    EXPECT_NE(e.find("rm " + ck.string()), std::string::npos) << e;  // says what to do
  }
  put_bytes(ck, intact.substr(0, intact.size() / 2));  // truncated
  EXPECT_NE(read_error(tmp.path(), o, hash).find("is damaged"), std::string::npos);
  put_bytes(ck, intact.substr(0, intact.size() - 1));
  EXPECT_NE(read_error(tmp.path(), o, hash).find("is damaged"), std::string::npos);
  put_bytes(ck, intact + "x");  // appended
  EXPECT_NE(read_error(tmp.path(), o, hash).find("is damaged"), std::string::npos);
  // In the middle, past the header (the reviewer's 0xFF bytes):
  std::string middle = intact;
  for (std::size_t i = 0; i < 4; ++i) middle[middle.size() / 2 + i] = char(0xFF);
  put_bytes(ck, middle);
  const std::string e = read_error(tmp.path(), o, hash);
  EXPECT_NE(e.find("is damaged (its FNV-1a 64 checksum does not match"), std::string::npos) << e;
  EXPECT_NE(e.find("delete it"), std::string::npos) << e;
  put_bytes(ck, intact);
  EXPECT_EQ(read_error(tmp.path(), o, hash), "");
}

TEST(GainRegionCheckpointTest, RefusesAFormatOneCheckpointByItsFormat) {
  const test::TempDir tmp("qc_ckpt_");
  const GainRegionOptions o = gain_region_preset("eso-gains", {});
  const std::string hash = gain_region_config_hash(o);
  ByteWriter w;  // format 1: the same strings, no checksum
  w.put_string("QCGRCKPT1");
  w.put_string(hash);
  w.put_string(QUADCERT_VERSION);
  w.put_string(encode_gain_region_state({}));
  fs::create_directories(tmp.path());
  put_bytes(gain_region_checkpoint_path(tmp.path()), w.bytes());
  const std::string e = read_error(tmp.path(), o, hash);
  EXPECT_NE(e.find("checkpoint format 1"), std::string::npos) << e;
  EXPECT_NE(e.find("reads format 2"), std::string::npos) << e;
}

TEST(GainRegionCheckpointTest, RemovesTheTemporariesOfDeadProcessesOnly) {
  const test::TempDir tmp("qc_ckpt_");
  fs::create_directories(tmp.path());
  const pid_t child = ::fork();  // a process that has ended: its PID names no process now
  if (child == 0) _exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);
  const std::string tmp_name = ".gain-region.checkpoint.tmp.";
  const std::string dead = std::to_string(child);
  const std::string live = std::to_string(::getppid());  // alive: it runs this test
  const std::string self = std::to_string(::getpid());
  for (const auto& name :
       {tmp_name + dead, tmp_name + dead + ".2", tmp_name + live, tmp_name + self, tmp_name + "abc",
        std::string("notes.txt"), ".region.json.tmp." + dead}) {
    put_bytes(tmp.path() / name, "x");
  }
  const auto removed = remove_stale_checkpoint_temporaries(tmp.path());
  EXPECT_EQ(removed.size(), 2u);
  EXPECT_FALSE(fs::exists(tmp.path() / (tmp_name + dead)));
  EXPECT_FALSE(fs::exists(tmp.path() / (tmp_name + dead + ".2")));
  for (const auto& name : {tmp_name + live, tmp_name + self, tmp_name + "abc",
                           std::string("notes.txt"), ".region.json.tmp." + dead}) {
    EXPECT_TRUE(fs::exists(tmp.path() / name)) << name;
  }
}

}  // namespace
}  // namespace qc
