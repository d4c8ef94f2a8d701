// SPDX-License-Identifier: MIT
#include "report/gain_region_checkpoint.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "../support/cli_run.h"
#include "core/error.h"
#include "report/atomic_file.h"
#include "report/gain_region_report.h"
#include "report/output_folder.h"
#include "scenario/gain_region_toml.h"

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

}  // namespace
}  // namespace qc
