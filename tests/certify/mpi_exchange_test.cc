// SPDX-License-Identifier: MIT
#include "quadcert/certify/mpi_exchange.h"

#include <gtest/gtest.h>

#include <cstdlib>

namespace qc {
namespace {

/// Sets an environment variable for the life of the object (and removes it after).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) { setenv(name, value, 1); }
  ~ScopedEnv() { unsetenv(name_); }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
};

TEST(MpiExchangeTest, ALauncherIsRecognisedByItsEnvironment) {
  if (launched_by_mpi()) GTEST_SKIP() << "this test itself runs under an MPI launcher";
  EXPECT_FALSE(launched_by_mpi());
  EXPECT_EQ(MpiExchange::start_if_launched(), nullptr);  // not launched: no MPI, one process
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"}) {
    const ScopedEnv env(name, "1");
    EXPECT_TRUE(launched_by_mpi()) << name;
  }
  EXPECT_FALSE(launched_by_mpi());
}

}  // namespace
}  // namespace qc
